#include "option_checks.hpp"

#include <cctype>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <cstdio>
#include <system_error>

namespace scaleup::cli {
namespace {

// A value in a message, a short printable excerpt: quoted as the text it is, or (for an option
// that takes a number) as written when it is one.
std::string shown(const std::string& text) { return show_value(nlohmann::json(text)); }
std::string shown_number(const std::string& text) {
  return plain_number(text) ? input_excerpt(text) : shown(text);
}

std::string num(double x, const Limits& l) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%g", x / l.unit_si);
  return *l.unit ? std::string(buffer) + " " + l.unit : std::string(buffer);
}

// In words for messages ("above 0 rpm and at most 1000 rpm"), as an interval for --help.
std::string in_words(const Limits& l) {
  std::string low = l.low_open && l.low == 0 ? std::string("greater than zero")
                    : (l.low_open ? "above " : "at least ") + num(l.low, l);
  if (std::isinf(l.high)) return low;
  if (!l.low_open && !l.high_open) return "from " + num(l.low, l) + " to " + num(l.high, l);
  return low + (l.high_open ? " and below " : " and at most ") + num(l.high, l);
}
std::string as_interval(const Limits& l) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%c%g, %g%c", l.low_open ? '(' : '[', l.low / l.unit_si,
                l.high / l.unit_si, l.high_open || std::isinf(l.high) ? ')' : ']');
  return *l.unit ? std::string(buffer) + " " + l.unit : std::string(buffer);
}

// The offset of the first byte that does not belong to a valid UTF-8 sequence.
std::optional<std::size_t> invalid_utf8_at(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    // Continuation bytes after the lead byte: 110xxxxx 1, 1110xxxx 2, 11110xxx 3.
    const int more = c < 0x80           ? 0
                     : (c >> 5) == 0x6  ? 1
                     : (c >> 4) == 0xE  ? 2
                     : (c >> 3) == 0x1E ? 3
                                        : -1;
    if (more < 0 || (more > 0 && i + static_cast<std::size_t>(more) >= s.size())) return i;
    std::uint32_t cp = more == 0 ? c : c & (0x3F >> more);
    for (int k = 1; k <= more; ++k) {
      const auto next = static_cast<unsigned char>(s[i + k]);
      if ((next >> 6) != 0x2) return i;
      cp = (cp << 6) | (next & 0x3F);
    }
    const std::uint32_t least[] = {0, 0x80, 0x800, 0x10000};
    if (cp < least[more] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return i;
    i += static_cast<std::size_t>(more) + 1;
  }
  return std::nullopt;
}

}  // namespace

std::optional<double> plain_number(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  // from_chars reads "inf" and "nan" too; a plain number starts with a digit or a point.
  const std::string_view digits = text.substr(!text.empty() && text.front() == '-' ? 1 : 0);
  if (digits.empty() || !(std::isdigit(static_cast<unsigned char>(digits.front())) ||
                          digits.front() == '.'))
    return std::nullopt;
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    return std::nullopt;
  return value;
}

namespace {

double within(std::string_view option, const std::string& shown_value, double value,
              const Limits& l) {
  const bool above = l.low_open ? value > l.low : value >= l.low;
  const bool below = l.high_open ? value < l.high : value <= l.high;
  if (!(std::isfinite(value) && above && below))
    throw InputError(std::string(option) + " = " + shown_value + ": must be " + in_words(l) +
                     (*l.hint ? std::string(" (") + l.hint + ")" : std::string()));
  return value;
}

}  // namespace

double checked(std::string_view option, const std::string& text, double value,
               const Limits& limits) {
  return within(option, shown(text), value, limits);
}

double checked(std::string_view option, double value, const Limits& limits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return within(option, text, value, limits);
}

long long checked_whole(std::string_view option, long long value, long long low,
                        long long high) {
  if (value < low || value > high)
    throw InputError(std::string(option) + " = " + std::to_string(value) +
                     ": must be a whole number from " + std::to_string(low) + " to " +
                     std::to_string(high));
  return value;
}

double option_value(std::string_view option, const std::string& text, Dimension dimension,
                    double bare_to_si, const Limits& limits) {
  const std::optional<double> bare = plain_number(text);
  const double value = bare ? *bare * bare_to_si
                            : parse_quantity(nlohmann::json(text), dimension, option);
  return checked(option, text, value, limits);
}

CLI::Option* whole_in(CLI::Option* option, long long low, long long high) {
  const std::string name = option->get_name();
  const std::string range = "from " + std::to_string(low) + " to " + std::to_string(high);
  return option->check(CLI::Validator(
      [name, low, high, range](std::string& text) {
        long long value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (text.empty() || ec != std::errc() || end != text.data() + text.size() ||
            value < low || value > high)
          throw InputError(name + " = " + shown_number(text) + ": must be a whole number " +
                           range);
        text = std::to_string(value);  // CLI11 itself would read "010" as octal
        return std::string();
      },
      "[" + std::to_string(low) + ", " + std::to_string(high) + "]"));
}

CLI::Option* number_in(CLI::Option* option, const Limits& limits) {
  const std::string name = option->get_name();
  return option->check(CLI::Validator(
      [name, limits](std::string& text) {
        const std::optional<double> value = plain_number(text);
        if (!value)
          throw InputError(name + " = " + shown(text) + ": must be a decimal number " +
                           in_words(limits));
        within(name, shown_number(text), *value, limits);
        return std::string();
      },
      as_interval(limits)));
}

CLI::Option* quantity_in(CLI::Option* option, Dimension dimension, const Limits& limits,
                         double bare_to_si) {
  const std::string name = option->get_name();
  return option->check(CLI::Validator(
      [name, dimension, limits, bare_to_si](std::string& text) {
        option_value(name, text, dimension, bare_to_si, limits);
        return std::string();
      },
      as_interval(limits)));
}

CLI::Option* add_quantity(CLI::App* command, const std::string& name,
                          std::optional<double>& target, Dimension dimension, double bare_to_si,
                          const Limits& limits, const std::string& help) {
  return command->add_option_function<std::string>(
      name,
      [&target, name, dimension, bare_to_si, limits](const std::string& text) {
        target = option_value(name, text, dimension, bare_to_si, limits);
      },
      help);
}

void require_utf8(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    if (option->get_type_size() == 0) continue;  // a flag has no value
    const std::string name = option->get_name();
    option->check(CLI::Validator(
        [name](std::string& text) {
          if (const auto at = invalid_utf8_at(text))
            throw InputError(name + " = " + shown(text) + ": not valid UTF-8 (byte " +
                             std::to_string(*at + 1) + ")");
          return std::string();
        },
        ""));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) require_utf8(*sub);
}

}  // namespace scaleup::cli
