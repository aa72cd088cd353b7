// Key-by-key reading of input objects, so that every bad input names its key (issue #2, Inputs).
#include "scaleup/scaling.hpp"

#include <cmath>
#include <cstdint>

namespace scaleup {

InputObject::InputObject(const nlohmann::json& value, std::string path)
    : value_(&value), path_(std::move(path)) {
  if (!value.is_object())
    throw InputError((path_.empty() ? std::string("input") : path_) + " = " + show_value(value) +
                     ": expected an object");
}

std::string InputObject::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool InputObject::has(std::string_view key) const { return value_->contains(key); }

void InputObject::fail(std::string_view key, std::string_view why) const {
  const std::string shown = has(key) ? " = " + show_value(value_->at(std::string(key))) : "";
  throw InputError(path_of(key) + shown + ": " + std::string(why));
}

const nlohmann::json& InputObject::at(std::string_view key) const {
  auto it = value_->find(key);
  if (it == value_->end()) throw InputError(path_of(key) + ": missing");
  read_.emplace(key);
  return *it;
}

const nlohmann::json& InputObject::raw(std::string_view key) const { return at(key); }

static void check_bound(const InputObject& in, std::string_view key, double x, Bound b) {
  if (b == Bound::positive && !(x > 0.0)) in.fail(key, "must be greater than zero");
  if (b == Bound::non_negative && !(x >= 0.0)) in.fail(key, "must not be negative");
}

double InputObject::quantity(std::string_view key, Dimension d, Bound b) const {
  const double x = parse_quantity(at(key), d, path_of(key));
  check_bound(*this, key, x, b);
  return x;
}

std::optional<double> InputObject::optional_quantity(std::string_view key, Dimension d,
                                                     Bound b) const {
  if (!has(key)) return std::nullopt;
  return quantity(key, d, b);
}

double InputObject::number(std::string_view key, Bound b) const {
  return quantity(key, Dimension::dimensionless, b);
}

std::optional<double> InputObject::optional_number(std::string_view key, Bound b) const {
  return optional_quantity(key, Dimension::dimensionless, b);
}

long InputObject::integer(std::string_view key, long min_value, long max_value) const {
  const nlohmann::json& v = at(key);
  const std::string range =
      "a whole number from " + std::to_string(min_value) + " to " + std::to_string(max_value);
  // Compared in the type the JSON holds, before any narrowing: 1e12 or 4294967298 must not wrap.
  bool inside = false;
  if (v.is_number_unsigned()) {
    const std::uint64_t x = v.get<std::uint64_t>();
    inside = max_value >= 0 && x <= static_cast<std::uint64_t>(max_value) &&
             (min_value <= 0 || x >= static_cast<std::uint64_t>(min_value));
  } else if (v.is_number_integer()) {
    const std::int64_t x = v.get<std::int64_t>();
    inside = x >= min_value && x <= max_value;
  } else if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::floor(x) != x) fail(key, "expected " + range);
    inside = x >= static_cast<double>(min_value) && x <= static_cast<double>(max_value);
    if (inside) return static_cast<long>(x);
  } else {
    fail(key, "expected " + range);
  }
  if (!inside) fail(key, "must be " + range);
  return v.get<long>();
}

std::optional<long> InputObject::optional_integer(std::string_view key, long min_value,
                                                  long max_value) const {
  if (!has(key)) return std::nullopt;
  return integer(key, min_value, max_value);
}

std::string InputObject::text(std::string_view key) const {
  const nlohmann::json& v = at(key);
  if (!v.is_string()) fail(key, "expected a string");
  return v.get<std::string>();
}

std::optional<std::string> InputObject::optional_text(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return text(key);
}

bool InputObject::flag(std::string_view key, bool fallback) const {
  if (!has(key)) return fallback;
  const nlohmann::json& v = at(key);
  if (!v.is_boolean()) fail(key, "expected true or false");
  return v.get<bool>();
}

InputObject InputObject::object(std::string_view key) const {
  return InputObject(at(key), path_of(key));
}

std::optional<InputObject> InputObject::optional_object(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return object(key);
}

void InputObject::reject_unknown() const {
  for (auto it = value_->begin(); it != value_->end(); ++it)
    if (!read_.contains(it.key()))
      throw InputError(path_of(input_excerpt(it.key())) + " = " + show_value(it.value()) +
                       ": unknown key");
}

}  // namespace scaleup
