// Checkpoint files (issue 15): the header names its format, payload size and checksum, and a file
// that is damaged, truncated, of another format or written for another scene is refused with an
// InputError naming the file and what is wrong, before anything of it is used. That a good file
// continues a run bit for bit is tested in test_conservation.cpp, test_replay.cpp and
// test_sorting.cpp.
#include <catch2/catch.hpp>

#include "scaleup/dem.hpp"
#include "scaleup/scaling.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using namespace scaleup::dem;
using scaleup::InputError;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

Scene small_sprayed_drum() {
  Scene s;
  s.drum_diameter_m = 0.06;
  s.drum_length_m = 0.02;
  s.speed_rad_per_s = 2.0;
  s.particle_size.mean_m = 5e-3;
  s.particle_count = 60;
  s.settle_max_s = 0.05;
  s.liquid = LiquidModel{};
  SprayModel spray;
  spray.flow_rate_m3_per_s = 1e-5;
  spray.nozzles = {Nozzle{0.01, 0.0, 0.02}};
  s.spray = spray;
  return s;
}

// The message of the InputError that loading `path` into `scene` throws ("" if none).
std::string refusal(const Scene& scene, const std::string& path) {
  try {
    Simulation::load_checkpoint(scene, path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string header_refusal(const std::string& bytes) {
  try {
    read_checkpoint_header(bytes, "x.sim");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("checkpoint header: written, read back, and every damage named", "[dem][checkpoint]") {
  const std::string payload = "some payload bytes";
  const std::string file = checkpoint_header_bytes(payload) + payload;
  const CheckpointHeader h = read_checkpoint_header(file, "x.sim");
  CHECK(h.format == CheckpointHeader::current_format);
  CHECK(h.payload_size == payload.size());
  CHECK(h.header_size + h.payload_size == file.size());
  CHECK(h.checksum == fnv1a64(payload));
  // FNV-1a 64's published test vectors.
  CHECK(fnv1a64("") == 0xcbf29ce484222325ULL);
  CHECK(fnv1a64("a") == 0xaf63dc4c8601ec8cULL);

  CHECK(header_refusal("") == "x.sim: empty file, not a scaleup checkpoint");
  CHECK_THAT(header_refusal("PK\x03\x04 a zip file"),
             Catch::StartsWith("x.sim: not a scaleup checkpoint"));
  CHECK(header_refusal("scaleup-check") == "x.sim: truncated at byte 13 of its header");
  CHECK(header_refusal(file.substr(0, 25)) == "x.sim: truncated at byte 25 of its header");
  // The format 6 files of earlier builds began with the same text: named by their format.
  CHECK(header_refusal(std::string("scaleup-checkpoint-6\0rest", 25)) ==
        "x.sim: checkpoint format 6, this build reads 10 (written by another version of scaleup)");
  CHECK_THAT(header_refusal("scaleup-checkpoint-x"), Catch::Contains("no format number"));
  CHECK(header_refusal(file.substr(0, file.size() - 3)) ==
        "x.sim: truncated at byte " + std::to_string(file.size() - 3) + " of " +
            std::to_string(file.size()) + " (file incomplete)");
  CHECK_THAT(header_refusal(file + "x"), Catch::EndsWith("(file damaged)"));
  std::string flipped = file;
  flipped.back() ^= 0x01;
  CHECK(header_refusal(flipped) == "x.sim: checksum mismatch (file damaged)");
  // A size field of 2^64 - 1 is compared, never allocated.
  std::string huge = file;
  for (std::size_t k = 0; k < 8; ++k) huge[h.header_size - 16 + k] = '\xff';
  CHECK_THAT(header_refusal(huge), Catch::Contains("of more than 2^64 (file incomplete)"));
}

TEST_CASE("a damaged, truncated or foreign checkpoint is refused naming the file",
          "[dem][checkpoint]") {
  const Scene scene = small_sprayed_drum();
  Simulation sim(scene);
  sim.settle();
  sim.step(300);
  const std::string path = "checkpoint_damage_test.sim";
  sim.save_checkpoint(path);
  const std::string good = slurp(path);
  REQUIRE(refusal(scene, path).empty());
  const Simulation loaded = Simulation::load_checkpoint(scene, path);
  CHECK(loaded.steps() == sim.steps());
  CHECK(loaded.liquid_sprayed_kg() == sim.liquid_sprayed_kg());

  SECTION("one byte flipped in the payload") {
    std::string bad = good;
    bad[bad.size() / 2] ^= 0x10;
    write(path, bad);
    CHECK(refusal(scene, path) == path + ": checksum mismatch (file damaged)");
  }
  SECTION("cut short") {
    write(path, good.substr(0, good.size() / 3));
    CHECK(refusal(scene, path) == path + ": truncated at byte " +
                                      std::to_string(good.size() / 3) + " of " +
                                      std::to_string(good.size()) + " (file incomplete)");
  }
  SECTION("another format") {
    // The number of the format before this one (built whole: GCC 12 warns, wrongly, of overlap in
    // std::string::replace here).
    const std::string bad = good.substr(0, 19) + "9" + good.substr(21);
    write(path, bad);
    CHECK_THAT(refusal(scene, path), Catch::StartsWith(path + ": checkpoint format 9, this "
                                                              "build reads 10"));
  }
  SECTION("not a checkpoint at all, or not a file") {
    write(path, "{\"simulation\": 1}");
    CHECK_THAT(refusal(scene, path), Catch::StartsWith(path + ": not a scaleup checkpoint"));
    CHECK_THAT(refusal(scene, "no_such_checkpoint.sim"), Catch::Contains("no such file"));
    CHECK_THAT(refusal(scene, "."), Catch::Contains("not a regular file"));
  }
  SECTION("written for another scene") {
    Scene other = scene;
    other.drum_diameter_m = 0.07;
    CHECK_THAT(refusal(other, path),
               Catch::StartsWith(path + ": written for another scene (drum diameter 0.06 m in "
                                        "the checkpoint, 0.07 m in this scene)"));
    Scene reseeded = scene;
    reseeded.seed = 2;
    CHECK_THAT(refusal(reseeded, path), Catch::Contains("seed 1 in the checkpoint"));
    Scene dry = scene;
    dry.spray.reset();
    dry.liquid.reset();
    CHECK_THAT(refusal(dry, path), Catch::Contains("written for another scene (spray yes"));
    Scene softer = scene;
    softer.wall.static_friction = 0.3;
    CHECK_THAT(refusal(softer, path), Catch::EndsWith("(its materials, rolling model, gravity, "
                                                      "spray or liquid settings differ from this "
                                                      "scene's)"));
  }
  SECTION("a payload whose checksum was recomputed over a forged array size") {
    // Past the checksum only this build's own writer could have made the file; the sizes are
    // still checked before any allocation, so a forged count is refused, not allocated.
    const CheckpointHeader h = read_checkpoint_header(good, path);
    std::string payload = good.substr(h.header_size);
    const std::size_t first_array = 4 * 8 + 8 + 4 + 8;  // after the scene signature
    for (std::size_t k = 0; k < 8; ++k) payload[first_array + k] = k == 7 ? '\x10' : '\0';
    write(path, checkpoint_header_bytes(payload) + payload);
    CHECK_THAT(refusal(scene, path),
               Catch::StartsWith(path + ": damaged: an array of 1152921504606846976 entries"));
  }
  std::remove(path.c_str());
}
