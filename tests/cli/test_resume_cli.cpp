// Resuming a run from its checkpoints (issue 15), through the real executable: a run killed in its
// last revolution resumes to the report of the uninterrupted run, and a damaged checkpoint or
// invocation.json is refused with one line naming the file and what is wrong (exit 2). `simulate`
// keeps no checkpoints; `verify` runs the same run loop (lib/verify/src/run_scene.cpp) and is the
// command that resumes, so it is the one driven here.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "cli/cli_run.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <thread>
#include <vector>

namespace scaleup_resume_cli {

namespace fs = std::filesystem;
using nlohmann::json;
using namespace scaleup::testing::cli;

// The tiny verify case with four times its spray rate: the spray ends within 1.5 revolutions and
// the runs take 1.65, all simulated directly (too short for a replay).
const std::string& lab() {
  static const std::string path = [] {
    json input = json::parse(slurp(std::string(SCALEUP_DATA_DIR) + "/tiny_verify_lab.json"));
    input["spray"]["flow_rate"] = "24 L/h";
    const fs::path p = scratch_dir("resume_cli") / "fast_spray_lab.json";
    std::ofstream(p) << input.dump(2);
    return p.string();
  }();
  return path;
}

// One run after the other (--cores 1), so that the lab run's last revolution comes while the plant
// has not started; a checkpoint every 0.05 s of wall time, so that one falls inside it.
std::vector<std::string> verify_args(const fs::path& out) {
  return {"verify", lab(), "--scale", "2", "--diameter-ratio", "16", "--settle", "0.3 s",
          "--replay", "off", "--replicates", "1", "--cores", "1", "--checkpoint-every", "0.05 s",
          "--out",
          out.string()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << bytes;
}

// The lab run's state as last checkpointed (null while there is none or it is being replaced).
json lab_state(const fs::path& dir) {
  const std::string text = slurp(dir / "checkpoints/lab_seed1.state.json");
  const json j = json::parse(text, nullptr, false);
  return j.is_discarded() || !j.contains("state") ? json() : j["state"];
}

double last_sample_revolutions(const json& state) {
  return state.is_null() ? -1.0 : state["rows"].back()[1].get<double>();
}

double lab_revolutions() {
  std::vector<std::string> args = verify_args(fresh("resume_cli", "plan"));
  args.push_back("--dry-run");
  const Run plan = run_scaleup(args);
  REQUIRE(plan.exit_code == 0);
  return json::parse(plan.out)["run_revolutions"][0].get<double>();
}

// A verify run killed (SIGKILL: nothing saved on the way out) once the lab run has checkpointed
// inside its last revolution, with samples of that revolution already taken; tried again if the
// kill came too late.
struct Killed {
  fs::path dir;
  double revolutions = 0, at = 0;
};

const Killed& killed_in_last_revolution() {
  static const Killed killed = [] {
    Killed k;
    k.revolutions = lab_revolutions();
    for (int attempt = 0; attempt < 4; ++attempt) {
      k.dir = fresh("resume_cli", "killed");
      const std::string command = command_line(verify_args(k.dir)) + " >/dev/null 2>&1";
      const pid_t pid = fork();
      REQUIRE(pid >= 0);
      if (pid == 0) {
        execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
      while (std::chrono::steady_clock::now() < deadline &&
             last_sample_revolutions(lab_state(k.dir)) < k.revolutions - 0.8)
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      kill(pid, SIGKILL);
      waitpid(pid, nullptr, 0);
      k.at = last_sample_revolutions(lab_state(k.dir));
      if (k.at > k.revolutions - 1.0 && k.at < k.revolutions - 0.01) return k;
    }
    FAIL("the lab run was never caught inside its last revolution");
    return k;
  }();
  return killed;
}

// A copy of the killed run's folder, to damage or resume without touching the original.
fs::path copy_of_killed(const std::string& name) {
  const fs::path to = fresh("resume_cli", name);
  fs::copy(killed_in_last_revolution().dir, to, fs::copy_options::recursive);
  return to;
}

// report.json without what depends on the wall clock or on having been resumed.
json comparable_report(const fs::path& dir) {
  json r = json::parse(slurp(dir / "report.json"));
  r.erase("timings");
  for (json& scale : r["scales"])
    for (json& run : scale["runs"]) run.erase("wall_time_s");
  return r;
}

}  // namespace scaleup_resume_cli

using namespace scaleup_resume_cli;

TEST_CASE("a run killed in its last revolution resumes to the uninterrupted run's report",
          "[resume][verify]") {
  const fs::path straight = fresh("resume_cli", "straight");
  const Run uninterrupted = run_scaleup(verify_args(straight));
  INFO(uninterrupted.err);
  REQUIRE(uninterrupted.exit_code == 0);

  const Killed& killed = killed_in_last_revolution();
  INFO("killed at " << killed.at << " of " << killed.revolutions << " rev");
  const fs::path dir = copy_of_killed("resumed");
  const Run resumed = run_scaleup({"verify", "--resume", dir.string(), "--json"});
  INFO(resumed.err);
  REQUIRE(resumed.exit_code == 0);
  // Every figure of every run: regime, warnings (which name samples without a fitted surface),
  // RSD at the end of spray, curves, steps, replay.
  CHECK(comparable_report(dir) == comparable_report(straight));
  for (const char* csv : {"rsd_lab_seed1.csv", "rsd_plant_seed1.csv", "rsd_curves_lab.csv",
                          "rsd_curves_plant.csv"}) {
    INFO(csv);
    CHECK(slurp(dir / csv) == slurp(straight / csv));
  }
}

TEST_CASE("a damaged checkpoint or invocation.json is refused with one line naming it",
          "[resume][verify]") {
  struct Case {
    std::string name;
    std::function<void(const fs::path&)> damage;
    std::string message;  // after "scaleup: error: DIR/"
  };
  const auto sim_file = [](const fs::path& dir) {
    const json state = lab_state(dir);
    REQUIRE(!state.is_null());
    return dir / "checkpoints" / state["simulation"].get<std::string>();
  };
  const auto edit_options = [](const std::function<void(json&)>& edit) {
    return [edit](const fs::path& dir) {
      json inv = json::parse(slurp(dir / "invocation.json"));
      edit(inv["options"]);
      write_bytes(dir / "invocation.json", inv.dump());
    };
  };
  const std::vector<Case> cases = {
      {"sim_flipped",
       [&](const fs::path& d) {
         std::string b = slurp(sim_file(d));
         b[b.size() / 2] ^= 0x20;
         write_bytes(sim_file(d), b);
       },
       ".sim: checksum mismatch (file damaged)"},
      {"sim_truncated",
       [&](const fs::path& d) { write_bytes(sim_file(d), slurp(sim_file(d)).substr(0, 1000)); },
       ".sim: truncated at byte 1000 of "},
      {"state_edited",
       [](const fs::path& d) {
         std::string t = slurp(d / "checkpoints/lab_seed1.state.json");
         t[t.find("\"settled\":") + 10] = t[t.find("\"settled\":") + 10] == 't' ? 'T' : 'F';
         write_bytes(d / "checkpoints/lab_seed1.state.json", t);
       },
       "lab_seed1.state.json: checksum mismatch (file damaged)"},
      {"state_truncated",
       [](const fs::path& d) {
         const std::string t = slurp(d / "checkpoints/lab_seed1.state.json");
         write_bytes(d / "checkpoints/lab_seed1.state.json", t.substr(0, t.size() / 2));
       },
       "lab_seed1.state.json: truncated at byte "},
      {"state_of_format_1",  // as written before states had a format and checksum
       [](const fs::path& d) {
         write_bytes(d / "checkpoints/lab_seed1.state.json", lab_state(d).dump());
       },
       "lab_seed1.state.json: run state format 1 (no format or checksum), this build reads 3"},
      {"seed_missing", edit_options([](json& o) { o.erase("seed"); }),
       "invocation.json: options.seed: missing (damaged; start the run again without --resume)"},
      {"replicates_text", edit_options([](json& o) { o["replicates"] = "two"; }),
       "invocation.json: options.replicates: expected an integer"},
      {"fidelity_number", edit_options([](json& o) { o["fidelity"]["settle"] = 5; }),
       "invocation.json: options.fidelity.settle: expected a string"},
      {"options_array", edit_options([](json& o) { o = json::array({1}); }),
       "invocation.json: options: expected an object"},
  };
  for (const Case& c : cases) {
    const fs::path dir = copy_of_killed(c.name);
    c.damage(dir);
    const Run r = run_scaleup({"verify", "--resume", dir.string()});
    INFO(c.name << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Catch::StartsWith("scaleup: error: " + dir.string() + "/") &&
                          Catch::Contains(c.message));
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(dir / "report.json"));
  }
}
