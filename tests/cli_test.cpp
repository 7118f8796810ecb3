// The ooze binary, run as a user would: exit codes, reports, statistics,
// dumps, save and load, and the messages for bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string output;  // stdout and stderr
};

Result ooze(const std::string& args) {
  const std::string command = std::string(OOZE_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  Result r;
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0)
    r.output.append(buf, n);
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ooze_cli_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
    return path(name);
  }
  static nlohmann::json read_json(const std::string& file) {
    std::ifstream in(file);
    return nlohmann::json::parse(in);
  }
  fs::path dir_;
};

TEST_F(Cli, RunWritesAReportWithEveryField) {
  const Result r = ooze("run dam_break --seconds 0.25 --report " + path("r.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("state hash"), std::string::npos);
  const auto j = read_json(path("r.json"));
  for (const char* key :
       {"steps", "sim_time", "wall_seconds", "threads", "particles", "state_hash", "nan_count",
        "outside_count", "max_speed", "density_error", "materials", "bodies"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["steps"], 15);
  EXPECT_EQ(j["particles"], 3000);
  EXPECT_EQ(j["nan_count"], 0);
  EXPECT_EQ(j["outside_count"], 0);
  EXPECT_EQ(j["state_hash"].get<std::string>().size(), 16u);
  ASSERT_EQ(j["materials"].size(), 1u);
  EXPECT_EQ(j["materials"][0]["name"], "water");
  EXPECT_EQ(j["materials"][0]["count"], 3000);
  EXPECT_TRUE(j["density_error"].contains("mean"));
  EXPECT_TRUE(j["bodies"].is_array());
}

TEST_F(Cli, ThreadCountDoesNotChangeTheStateHash) {
  ASSERT_EQ(ooze("run dam_break --seconds 0.2 --quiet --threads 1 --report " + path("1.json")).code,
            0);
  ASSERT_EQ(ooze("run dam_break --seconds 0.2 --quiet --threads 2 --report " + path("2.json")).code,
            0);
  EXPECT_EQ(read_json(path("1.json"))["state_hash"], read_json(path("2.json"))["state_hash"]);
  EXPECT_EQ(read_json(path("1.json"))["threads"], 1);
  EXPECT_EQ(read_json(path("2.json"))["threads"], 2);
}

TEST_F(Cli, StatsHaveAHeaderAndOneRowPerFrame) {
  ASSERT_EQ(ooze("run three_layers --seconds 0.1 --quiet --stats " + path("s.csv")).code, 0);
  std::ifstream in(path("s.csv"));
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("time,particles,kinetic_energy,max_speed,mean_density_error,", 0), 0u);
  for (const char* col : {"water.count", "oil.com_y", "mercury.max_y"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  int rows = 0;
  while (std::getline(in, line))
    ++rows;
  EXPECT_EQ(rows, 7);  // the start and 6 frames
}

TEST_F(Cli, DumpsParticleSnapshots) {
  ASSERT_EQ(
      ooze("run drop_in_pool --seconds 0.1 --quiet --dump " + path("d") + " --dump-every 0.05")
          .code,
      0);
  int files = 0;
  for (const auto& e : fs::directory_iterator(path("d"))) {
    ++files;
    std::ifstream in(e.path());
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    EXPECT_EQ(header, "id,material,x,y,vx,vy,density");
    EXPECT_NE(first.find(",water,"), std::string::npos);
  }
  EXPECT_EQ(files, 3);  // t = 0, 0.05, 0.1
}

TEST_F(Cli, SaveLoadAndContinueEqualsAnUninterruptedRun) {
  ASSERT_EQ(ooze("run jelly_drop --seconds 0.3 --quiet --report " + path("straight.json")).code, 0);
  ASSERT_EQ(ooze("run jelly_drop --seconds 0.15 --quiet --save " + path("state.bin")).code, 0);
  const Result r = ooze("run --load " + path("state.bin") + " --seconds 0.15 --quiet --report " +
                        path("resumed.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(read_json(path("resumed.json"))["state_hash"],
            read_json(path("straight.json"))["state_hash"]);
  EXPECT_EQ(read_json(path("resumed.json"))["steps"], 18);
}

TEST_F(Cli, ADamagedStateFileIsRefused) {
  write("junk.bin", "this is not a state");
  const Result r = ooze("run --load " + path("junk.bin"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("junk.bin"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("not an Ooze state file"), std::string::npos) << r.output;
}

TEST_F(Cli, ABlowUpStopsTheRunWritesTheReportAndExits1) {
  // One substep per frame and a hugely stiff fluid cannot be stable.
  const Result r = ooze(
      "run dam_break --seconds 2 --quiet --set substeps=1 --set "
      "materials.water.stiffness=200000 --report " +
      path("r.json"));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("FAILED in step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particles:"), std::string::npos) << r.output;
  const auto j = read_json(path("r.json"));
  ASSERT_FALSE(j["failure"].is_null());
  EXPECT_GE(j["failure"]["step"].get<int>(), 1);
  EXPECT_FALSE(j["failure"]["particle_ids"].empty());
}

TEST_F(Cli, CheckSummarisesAGoodScene) {
  const Result r = ooze("check two_fluids");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("particles"), std::string::npos);
  EXPECT_NE(r.output.find("water, oil"), std::string::npos) << r.output;
}

struct BadScene {
  const char* name;
  const char* text;
  const char* expected;  // must appear in the message
};

class CliBadScenes : public Cli, public ::testing::WithParamInterface<BadScene> {};

TEST_P(CliBadScenes, CheckAndRunExit2NamingFileLineAndKey) {
  const BadScene& bad = GetParam();
  const std::string file = write(std::string(bad.name) + ".json", bad.text);
  for (const char* cmd : {"check ", "run --seconds 0.1 "}) {
    const Result r = ooze(cmd + file);
    EXPECT_EQ(r.code, 2) << cmd << r.output;
    EXPECT_NE(r.output.find(std::string(bad.name) + ".json:" + bad.expected), std::string::npos)
        << cmd << r.output;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, CliBadScenes,
    ::testing::Values(
        BadScene{"syntax", "{\n  \"domain\": {\"width\": 1, \"height\": 1},\n  \"h\": 0.05,,\n}",
                 "3:13: syntax error"},
        BadScene{"unknown_key", "{\"domain\": {\"width\": 1, \"height\": 1},\n \"gravty\": [0, 0]}",
                 "2:2: unknown key \"gravty\" (did you mean \"gravity\"?)"},
        BadScene{"wrong_type", "{\"domain\": {\"width\": \"wide\", \"height\": 1}}",
                 "1:22: domain.width:"},
        BadScene{"negative",
                 "{\"domain\": {\"width\": 1, \"height\": 1},\n \"materials\": [{\"name\": "
                 "\"water\", \"viscosity_linear\": -1}]}",
                 "2:54: materials[0].viscosity_linear: must be >= 0, got -1"},
        BadScene{"zero_h", "{\"domain\": {\"width\": 1, \"height\": 1}, \"h\": 0}",
                 "1:44: h: must be > 0, got 0"},
        BadScene{"too_many",
                 "{\"domain\": {\"width\": 1, \"height\": 1}, \"particle_cap\": 10,\n \"blocks\": "
                 "[{\"shape\": \"rectangle\", \"material\": \"water\", \"min\": [0, 0], \"max\": "
                 "[0.5, 0.5]}]}",
                 "2:12: blocks: the blocks make 625 particles, more than particle_cap 10"},
        BadScene{
            "empty_block",
            "{\"domain\": {\"width\": 1, \"height\": 1},\n \"blocks\": [{\"shape\": \"rectangle\", "
            "\"material\": \"water\", \"min\": [0.5, 0.5], \"max\": [0.51, 0.51]}]}",
            "2:13: blocks[0]: contains no particles"},
        BadScene{"bad_material",
                 "{\"domain\": {\"width\": 1, \"height\": 1},\n \"blocks\": [{\"shape\": "
                 "\"circle\", \"material\": \"lava\", \"center\": [0.5, 0.5], \"radius\": 0.1}]}",
                 "2:45: blocks[0].material: unknown material \"lava\""},
        BadScene{"spacing",
                 "{\"domain\": {\"width\": 1, \"height\": 1},\n \"h\": 0.05, \"spacing\": 0.06}",
                 "2:24: spacing: must be < h (0.05), got 0.06"},
        BadScene{"polygon",
                 "{\"domain\": {\"width\": 1, \"height\": 1},\n \"blocks\": [{\"shape\": "
                 "\"polygon\", \"material\": \"water\", \"vertices\": [[0.1, 0.1], [0.5, 0.5]]}]}",
                 "2:67: blocks[0].vertices: a polygon needs at least 3 vertices, got 2"},
        BadScene{"duplicate",
                 "{\"domain\": {\"width\": 1, \"height\": 1},\n \"materials\": [{\"name\": "
                 "\"goo\"}, {\"name\": \"goo\"}]}",
                 "2:42: materials[1].name: duplicate material name \"goo\""},
        BadScene{"self_cohesion",
                 "{\"domain\": {\"width\": 1, \"height\": 1},\n \"cohesion\": [{\"materials\": "
                 "[\"oil\", \"oil\"], \"value\": 0.5}]}",
                 "2:29: cohesion[0].materials: a material cannot have cohesion with itself"},
        BadScene{"zero_direction",
                 "{\"domain\": {\"width\": 1, \"height\": 1},\n \"sources\": [{\"material\": "
                 "\"water\", \"position\": [0.5, 0.5], \"direction\": [0, 0]}]}",
                 "2:73: sources[0].direction: must not be zero"},
        BadScene{"missing", "{\"domain\": {\"width\": 1}}",
                 "1:12: domain: missing required key \"height\""}),
    [](const ::testing::TestParamInfo<BadScene>& info) { return std::string(info.param.name); });

TEST_F(Cli, ABadOverrideNamesTheFlag) {
  const Result r = ooze("run dam_break --seconds 0.1 --set materials.water.viscosity_linear=-1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("--set materials.water.viscosity_linear=-1"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("must be >= 0"), std::string::npos) << r.output;
}

TEST_F(Cli, BadUsageExits2) {
  EXPECT_EQ(ooze("run").code, 2);
  EXPECT_EQ(ooze("run dam_break --seconds -1").code, 2);
  EXPECT_EQ(ooze("run dam_break --dump " + path("d")).code, 2);  // no --dump-every
  EXPECT_EQ(ooze("run dam_break --frobnicate").code, 2);
  EXPECT_EQ(ooze("run no_such_scene_anywhere").code, 2);
  EXPECT_EQ(ooze("run dam_break --report /nonexistent/dir/r.json").code, 2);
}

TEST_F(Cli, ScenesListsEveryBuiltinScene) {
  const Result r = ooze("scenes");
  EXPECT_EQ(r.code, 0);
  for (const char* name :
       {"dam_break", "double_dam_break", "drop_in_pool", "two_fluids", "three_layers", "honey_coil",
        "jelly_drop", "clay", "fountain", "zero_g_drop"})
    EXPECT_NE(r.output.find(name), std::string::npos) << name;
}

TEST_F(Cli, HelpForEveryCommand) {
  EXPECT_EQ(ooze("--help").code, 0);
  for (const char* cmd : {"run", "check", "scenes"}) {
    const Result r = ooze(std::string(cmd) + " --help");
    EXPECT_EQ(r.code, 0) << cmd;
    EXPECT_NE(r.output.find("Usage"), std::string::npos) << cmd;
  }
}

}  // namespace
