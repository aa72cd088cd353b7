// The hardened input layer (issue 15): bounded JSON, duplicate keys, integers checked before
// narrowing, quantities that are plain decimals inside a physical range, regular files only, and
// messages that never echo more than an excerpt. Each case was a crash or a silent misreading.
#include "scaleup/scaling.hpp"

#include <catch2/catch.hpp>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

using namespace scaleup;

namespace {

std::string error_of_text(const std::string& text) {
  try {
    parse_json_text(text, "in.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string error_of_file(const std::string& path) {
  try {
    read_json_file(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string quantity_error(const nlohmann::json& v, Dimension d) {
  try {
    parse_quantity(v, d, "drum.diameter");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string integer_error(const nlohmann::json& v, long low, long high) {
  const nlohmann::json object = {{"nozzles", v}};
  try {
    InputObject(object, "spray").integer("nozzles", low, high);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("scaleup_input_layer_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace

TEST_CASE("input layer: JSON nested past the bound is refused, not recursed into", "[input]") {
  // 60,000 levels overflowed the stack when the message dumped the value (issue 15, kind 1).
  const std::string deep = std::string(60000, '[') + std::string(60000, ']');
  const std::string e = error_of_text("{\"drum\": " + deep + "}");
  CHECK(e.find("nested deeper than 64 levels") != std::string::npos);
  CHECK(e.find("drum") != std::string::npos);
  CHECK(e.size() < 200);
  // Exactly at the bound is still read.
  const std::string at_bound = std::string(max_input_depth, '[') + std::string(max_input_depth, ']');
  CHECK(error_of_text(at_bound).empty());
  CHECK(!error_of_text(std::string(max_input_depth + 1, '[') + std::string(max_input_depth + 1, ']'))
             .empty());
}

TEST_CASE("input layer: a key given twice is refused with its path", "[input]") {
  CHECK(error_of_text(R"({"speed": "17 rpm", "speed": "170 rpm"})") ==
        "in.json: speed: given twice (each key at most once)");
  CHECK(error_of_text(R"({"a": [1, {"b": 1, "c": {"d": 1, "d": 2}}]})") ==
        "in.json: a[1].c.d: given twice (each key at most once)");
  // The same key in sibling objects is not a duplicate.
  CHECK(error_of_text(R"({"a": {"x": 1}, "b": {"x": 1}, "c": [{"x": 1}, {"x": 2}]})").empty());
}

TEST_CASE("input layer: parse errors are one bounded line naming the file", "[input]") {
  const std::string e = error_of_text("{\"a\": \"" + std::string(100000, 'x') + "\" 1}");
  CHECK(e.rfind("in.json: not valid JSON", 0) == 0);
  CHECK(e.size() < 300);
  CHECK(e.find('\n') == std::string::npos);
  CHECK(error_of_text("{\"a\": 1e999}").rfind("in.json: not valid JSON", 0) == 0);
  CHECK(!error_of_text("{\"a\": \"\xff\"}").empty());  // not UTF-8
  CHECK(!error_of_text(std::string(max_input_bytes + 1, ' ')).empty());
}

TEST_CASE("input layer: only regular files are read", "[input]") {
  CHECK(error_of_file("/dev/zero") == "/dev/zero: not a regular file");
  CHECK(error_of_file("/") == "/: a directory, not a file");
  CHECK(error_of_file("/nonexistent/x.json").find("cannot open the file") != std::string::npos);
  const auto fifo = scratch("fifo");
  std::filesystem::remove(fifo);
  REQUIRE(mkfifo(fifo.c_str(), 0600) == 0);
  // Opened without a writer: this returned only when one came, i.e. never (issue 15, kind 9).
  CHECK(error_of_file(fifo.string()) == fifo.string() + ": not a regular file");
  std::filesystem::remove(fifo);
  const auto good = scratch("good.json");
  std::ofstream(good) << R"({"a": [1, 2]})";
  CHECK(read_json_file(good.string())["a"][1] == 2);
}

TEST_CASE("input layer: integers are range-checked before narrowing", "[input]") {
  // 1e12 became -727,379,968 nozzles and 4294967298 became 2 (issue 15, kind 2).
  CHECK(integer_error(1e12, 1, 1000) == "spray.nozzles = 1000000000000.0: must be a whole number "
                                        "from 1 to 1000");
  CHECK(!integer_error(4294967298LL, 1, 1000).empty());
  CHECK(!integer_error(18446744073709551615ULL, 1, 1000).empty());
  CHECK(!integer_error(-1, 1, 1000).empty());
  CHECK(!integer_error(2.5, 1, 1000).empty());
  CHECK(!integer_error("3", 1, 1000).empty());
  CHECK(!integer_error(true, 1, 1000).empty());
  CHECK(integer_error(1000, 1, 1000).empty());
  CHECK(integer_error(4.0, 1, 1000).empty());
}

TEST_CASE("input layer: a quantity is a plain decimal with a known unit, nothing after it",
          "[input]") {
  CHECK(quantity_error("20 cm", Dimension::length).empty());
  CHECK(quantity_error(" 20cm ", Dimension::length).empty());
  CHECK(quantity_error("2e1 cm", Dimension::length).empty());
  for (const char* bad : {"0x14 cm", "inf cm", "nan cm", "20 cm x", "20 cmcm", "20 foo cm",
                          ".cm", "e5 cm", "- 20 cm", "20 rpm"}) {
    INFO(bad);
    const std::string e = quantity_error(bad, Dimension::length);
    CHECK(e.rfind("drum.diameter = \"", 0) == 0);
  }
}

TEST_CASE("input layer: quantities outside the physical range are refused with it", "[input]") {
  // A diameter of 1e308 m ended in "non-finite number in the output" naming no key (kind 3).
  CHECK(quantity_error(1e308, Dimension::length) ==
        "drum.diameter = 1e+308: outside the range accepted for a length, 1e-09 to 1000 m (or 0)");
  CHECK(!quantity_error("1e300 s", Dimension::time).empty());
  CHECK(!quantity_error("1e-300 m", Dimension::length).empty());
  CHECK(quantity_error("0 m", Dimension::length).empty());  // zero: for the bounds to judge
  CHECK(!quantity_error("1e10", Dimension::dimensionless).empty());
  // Every range is wide enough for the paper's drums and narrow enough to keep products finite.
  for (Dimension d : {Dimension::length, Dimension::time, Dimension::mass, Dimension::pressure}) {
    const PhysicalRange r = physical_range(d);
    CHECK(r.largest * r.largest * r.largest < 1e100);
    CHECK(r.smallest > 0.0);
  }
}

TEST_CASE("input layer: messages show at most an excerpt of a value", "[input]") {
  CHECK(show_value(nlohmann::json(std::string(10000, 'a'))).size() < 50);
  CHECK(show_value(nlohmann::json::parse("[[[[1]]]]")) == "[... 1 items]");
  CHECK(show_value(nlohmann::json::parse(R"({"a": 1, "b": 2})")) == "{... 2 keys}");
  CHECK(show_value(nlohmann::json("a\nb\xff")) == "\"a?b?\"");
  CHECK(split_number_and_unit("0.5 foo rev")->unit == "foo rev");
  CHECK(!split_number_and_unit("rev").has_value());
}
