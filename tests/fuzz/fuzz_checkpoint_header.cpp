// Fuzz target: a checkpoint file's header, as `--resume` checks a file before reading its payload.
// InputError is the refusal a damaged file must get; any other exception escapes and, like a crash
// or a sanitizer report, is a finding. Two more findings, from dem.hpp's contract: a header that
// is accepted must account for every byte and carry the payload's checksum, and the header that
// checkpoint_header_bytes writes before any payload (here, the input) must be accepted.
#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

namespace {

void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_checkpoint_header: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace dem = scaleup::dem;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const dem::CheckpointHeader h = dem::read_checkpoint_header(bytes, "fuzz.ckpt");
    require(h.format == dem::CheckpointHeader::current_format, "accepted another format");
    require(h.header_size <= size && h.payload_size == size - h.header_size,
            "accepted a file whose size is not header + payload");
    require(h.checksum == dem::fnv1a64(bytes.substr(h.header_size)),
            "accepted a payload whose checksum differs");
  } catch (const scaleup::InputError&) {
  }

  const std::string file = dem::checkpoint_header_bytes(bytes) + std::string(bytes);
  const dem::CheckpointHeader written = dem::read_checkpoint_header(file, "fuzz.ckpt");
  require(written.payload_size == size, "refused or misread the header it writes");
  return 0;
}
