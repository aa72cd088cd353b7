// The checkpoint's header: which format, how long the payload is, and its checksum. Kept apart
// from checkpoint.cpp with nothing but the standard library and InputError, because the fuzzer
// (issue 15) compiles this file alone; every read is bounded by `bytes`, and nothing here
// allocates from a size it read.
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <cstdint>
#include <string>
#include <string_view>

namespace scaleup::dem {
namespace {

constexpr std::string_view prefix = "scaleup-checkpoint-";
constexpr std::size_t max_format_digits = 9;  // fits a uint32 without overflow

// Little-endian on every host, so that a file names its sizes the same way wherever it is read.
std::uint64_t read_u64(std::string_view bytes, std::size_t at) {
  std::uint64_t v = 0;
  for (std::size_t k = 0; k < 8; ++k)
    v |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
  return v;
}

void append_u64(std::string& out, std::uint64_t v) {
  for (std::size_t k = 0; k < 8; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xFF));
}

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw InputError(path + ": " + why);
}

}  // namespace

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ULL;
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ULL;
  }
  return h;
}

std::string checkpoint_header_bytes(std::string_view payload) {
  std::string out(prefix);
  out += std::to_string(CheckpointHeader::current_format);
  out.push_back('\0');
  append_u64(out, payload.size());
  append_u64(out, fnv1a64(payload));
  return out;
}

CheckpointHeader read_checkpoint_header(std::string_view bytes, const std::string& path) {
  const std::size_t n = bytes.size();
  if (n == 0) refuse(path, "empty file, not a scaleup checkpoint");
  const std::size_t common = n < prefix.size() ? n : prefix.size();
  if (bytes.substr(0, common) != prefix.substr(0, common))
    refuse(path, "not a scaleup checkpoint (it does not begin with \"scaleup-checkpoint-\")");
  if (n < prefix.size()) refuse(path, "truncated at byte " + std::to_string(n) + " of its header");

  CheckpointHeader h;
  std::size_t at = prefix.size();
  std::uint32_t format = 0;
  std::size_t digits = 0;
  while (at < n && bytes[at] >= '0' && bytes[at] <= '9' && digits < max_format_digits) {
    format = format * 10 + static_cast<std::uint32_t>(bytes[at] - '0');
    ++at;
    ++digits;
  }
  if (at == n) refuse(path, "truncated at byte " + std::to_string(n) + " of its header");
  if (digits == 0 || bytes[at] != '\0')
    refuse(path, "not a scaleup checkpoint (no format number after \"scaleup-checkpoint-\")");
  ++at;
  h.format = format;
  if (format != CheckpointHeader::current_format)
    refuse(path, "checkpoint format " + std::to_string(format) + ", this build reads " +
                     std::to_string(CheckpointHeader::current_format) +
                     " (written by another version of scaleup)");

  if (n - at < 16) refuse(path, "truncated at byte " + std::to_string(n) + " of its header");
  h.payload_size = read_u64(bytes, at);
  h.checksum = read_u64(bytes, at + 8);
  at += 16;
  h.header_size = at;
  const std::uint64_t present = n - at;
  if (present < h.payload_size)
    refuse(path, "truncated at byte " + std::to_string(n) + " of " +
                     (h.payload_size > UINT64_MAX - at ? std::string("more than 2^64")
                                                       : std::to_string(at + h.payload_size)) +
                     " (file incomplete)");
  if (present > h.payload_size)
    refuse(path, std::to_string(n) + " bytes where the header says " +
                     std::to_string(at + h.payload_size) + " (file damaged)");
  if (fnv1a64(bytes.substr(at)) != h.checksum) refuse(path, "checksum mismatch (file damaged)");
  return h;
}

}  // namespace scaleup::dem
