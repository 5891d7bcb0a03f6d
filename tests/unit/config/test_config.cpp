// The trial-config loader: every error class names file, line and key; defaults fill in; --set
// overrides apply before validation; paths resolve config-relative, then asset-relative.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "config/trial_config.hpp"

namespace fs = std::filesystem;
using namespace haptel::config;

namespace {

// A pipeline schema stand-in: the loader must treat it like the real stage_schema().
constexpr SchemaEntry kPipelineSchema[] = {
    {"control.ik_lambda", HAPTEL_PARAM_NUMBER, "", "0.01", "damping"},
    {"control.ik_weights", HAPTEL_PARAM_NUMBER_LIST, "", "1,1,1,1,1,1", "weights"},
    {"estimation.estimator", HAPTEL_PARAM_STRING, "", "static", "which", "static|momentum_observer"},
    {"haptic_map.hold", HAPTEL_PARAM_STRING, "", "peak", "hold"},
    {"safety.enabled", HAPTEL_PARAM_BOOL, "", "true", "on"},
};

class ConfigFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("haptel_cfg_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "assets" / "urdf");
    std::ofstream(dir_ / "assets" / "urdf" / "ur5.urdf") << "<robot name='x'/>";
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text) {
    const fs::path p = dir_ / "trial.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  TrialConfig load(const std::string& text, const std::vector<std::string>& sets = {}) {
    return load_trial_config(write(text), sets, (dir_ / "assets").string(), kPipelineSchema);
  }
  std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
    try {
      load(text, sets);
    } catch (const ConfigError& e) {
      return e.what();
    }
    return "(no error)";
  }
  std::string file() const { return (dir_ / "trial.yaml").string(); }

  fs::path dir_;
};

const char* kMinimal =
    "backend:\n"
    "  plugin: fake\n"
    "  period_s: 0.002\n"
    "input: {plugin: recorded_poses, file: a.csv}\n";

}  // namespace

TEST_F(ConfigFiles, MinimalFileGetsEveryDefault) {
  const TrialConfig c = load(kMinimal);
  EXPECT_EQ(c.backend.plugin, "fake");
  EXPECT_EQ(c.backend.line, 2);
  ASSERT_EQ(c.backend.params.size(), 1u);
  EXPECT_EQ(c.backend.params[0].key, "period_s");
  EXPECT_EQ(c.backend.params[0].text, "0.002");
  EXPECT_EQ(c.backend.params[0].line, 3);
  EXPECT_EQ(c.input.plugin, "recorded_poses");
  EXPECT_DOUBLE_EQ(c.values.number("control.ik_lambda"), 0.01);
  EXPECT_DOUBLE_EQ(c.values.number("run.duration_s"), 60.0);
  EXPECT_EQ(c.values.string("estimation.estimator"), "static");
  // robot.urdf defaults to urdf/ur5.urdf, found in the asset folder
  EXPECT_EQ(c.urdf_path, (dir_ / "assets" / "urdf" / "ur5.urdf").string());
}

TEST_F(ConfigFiles, AKeyGivenTwiceNamesBothLines) {
  EXPECT_EQ(error_of(std::string(kMinimal) + "run:\n  seed: 3\n  duration_s: 5\n  seed: 4\n"),
            file() + ":8: run.seed: given twice (first at line 6)");
  EXPECT_EQ(error_of("backend:\n  plugin: fake\n  plugin: bullet\ninput: {plugin: recorded_poses, file: a.csv}\n"),
            file() + ":3: backend.plugin: given twice (first at line 2)");
}

TEST_F(ConfigFiles, AKeyThatIsNotAWordAndAFolderAreConfigErrors) {
  EXPECT_EQ(error_of(std::string(kMinimal) + "? [a, b]\n: 1\n"), file() + ":5: expected a key name, got a list");
  try {
    load_trial_config(dir_.string(), {}, (dir_ / "assets").string(), kPipelineSchema);
    FAIL() << "a folder was accepted as a config";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), dir_.string() + ": is a folder, expected a trial config file (YAML)");
  }
}

TEST_F(ConfigFiles, UnknownKeyNamesFileLineAndKey) {
  const std::string e = error_of(std::string(kMinimal) + "control:\n  ik_lambda: 0.1\n  ik_lamda: 0.2\n");
  EXPECT_EQ(e, file() + ":7: control.ik_lamda: unknown key (see README.md 'Config format' for the keys)");
}

TEST_F(ConfigFiles, UnknownTopLevelKey) {
  const std::string e = error_of(std::string(kMinimal) + "sceen: x.yaml\n");
  EXPECT_EQ(e, file() + ":5: sceen: unknown key (see README.md 'Config format' for the keys)");
}

TEST_F(ConfigFiles, WrongTypeSaysWhatWasExpected) {
  EXPECT_EQ(error_of(std::string(kMinimal) + "control:\n  ik_lambda: fast\n"),
            file() + ":6: control.ik_lambda: expected a number, got 'fast'");
  EXPECT_EQ(error_of(std::string(kMinimal) + "control:\n  ik_weights: [1, 2, x]\n"),
            file() + ":6: control.ik_weights: expected a list of numbers, got '1,2,x'");
  EXPECT_EQ(error_of(std::string(kMinimal) + "safety:\n  enabled: 3\n"),
            file() + ":6: safety.enabled: expected a boolean (true/false), got '3'");
  EXPECT_EQ(error_of(std::string(kMinimal) + "control: 3\n"), file() + ":5: control: expected a map of settings");
}

TEST_F(ConfigFiles, MissingSectionsAndPluginKey) {
  EXPECT_EQ(error_of("input: {plugin: x}\n"),
            file() + ": backend: missing required section (e.g. backend: {plugin: bullet})");
  EXPECT_EQ(error_of("backend: {period_s: 1}\ninput: {plugin: x}\n"),
            file() + ":1: backend: missing required key 'plugin' (the plug-in's name, see `haptel plugins`)");
}

TEST_F(ConfigFiles, InvalidYamlGivesTheLine) {
  const std::string e = error_of("backend:\n  plugin: fake\n input: [\n");
  EXPECT_EQ(e.rfind(file() + ":3: invalid YAML", 0), 0u) << e;
}

TEST_F(ConfigFiles, UnreadableFile) {
  try {
    load_trial_config((dir_ / "nope.yaml").string(), {}, "", kPipelineSchema);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "nope.yaml").string() + ": cannot open the file");
  }
}

TEST_F(ConfigFiles, SetOverridesApplyBeforeValidation) {
  const TrialConfig c =
      load(kMinimal, {"control.ik_lambda=0.5", "backend.period_s=0.008", "control.ik_weights=[2, 2, 2, 1, 1, 1]"});
  EXPECT_DOUBLE_EQ(c.values.number("control.ik_lambda"), 0.5);
  EXPECT_EQ(c.values.string("control.ik_weights"), "2,2,2,1,1,1");
  EXPECT_EQ(c.backend.params[0].text, "0.008");
  EXPECT_NE(c.effective_yaml.find("ik_lambda: 0.5"), std::string::npos) << c.effective_yaml;
  EXPECT_EQ(error_of(kMinimal, {"control.bogus=1"}),
            file() + " (--set): control.bogus: unknown key (see README.md 'Config format' for the keys)");
  EXPECT_EQ(error_of(kMinimal, {"no_equals_sign"}), "--set no_equals_sign: expected key.path=value");
}

TEST_F(ConfigFiles, RelativePathsResolveConfigFirstThenAssets) {
  std::ofstream(dir_ / "local.urdf") << "<robot name='y'/>";
  const TrialConfig c = load(std::string(kMinimal) + "robot:\n  urdf: local.urdf\n");
  EXPECT_EQ(c.urdf_path, (dir_ / "local.urdf").string());
  EXPECT_EQ(error_of(std::string(kMinimal) + "scene: missing.yaml\n"),
            file() + ": scene: file 'missing.yaml' not found next to the config nor in the assets");
}

TEST(CanonicalValue, Types) {
  EXPECT_EQ(canonical_value("yes", false, HAPTEL_PARAM_BOOL), "true");
  EXPECT_EQ(canonical_value(" 42 ", false, HAPTEL_PARAM_INT), "42");
  EXPECT_THROW(canonical_value("4.2", false, HAPTEL_PARAM_INT), std::invalid_argument);
  EXPECT_EQ(canonical_value("1e-3", false, HAPTEL_PARAM_NUMBER), "1e-3");
  EXPECT_THROW(canonical_value("nan", false, HAPTEL_PARAM_NUMBER), std::invalid_argument);
  EXPECT_EQ(canonical_value("1, 2 ,3", false, HAPTEL_PARAM_NUMBER_LIST), "1,2,3");
  EXPECT_THROW(canonical_value("", false, HAPTEL_PARAM_NUMBER_LIST), std::invalid_argument);
  EXPECT_THROW(canonical_value("a,b", true, HAPTEL_PARAM_STRING), std::invalid_argument);
}

TEST_F(ConfigFiles, AnEnumKeyTakesOnlyItsAllowedValuesNamingFileLineAndKey) {
  EXPECT_EQ(load(std::string(kMinimal) + "estimation:\n  estimator: momentum_observer\n")
                .values.string("estimation.estimator"),
            "momentum_observer");
  EXPECT_EQ(error_of(std::string(kMinimal) + "estimation:\n  estimator: kalman\n"),
            file() + ":6: estimation.estimator: expected static or momentum_observer, got 'kalman'");
  EXPECT_EQ(error_of(std::string(kMinimal) + "run:\n  mode: slow\n"),
            file() + ":6: run.mode: expected fast or realtime, got 'slow'");
  EXPECT_EQ(error_of(std::string(kMinimal) + "clutch: {source: foot}\n"),
            file() + ":5: clutch.source: expected auto, key or device, got 'foot'");
  // An override is checked like the file's own value.
  EXPECT_NE(
      error_of(kMinimal, {"clutch.key_mode=sticky"}).find("clutch.key_mode: expected hold or toggle, got 'sticky'"),
      std::string::npos);
}

TEST(SchemaEntry, AllowedValuesSplitTheList) {
  const SchemaEntry open{"k", HAPTEL_PARAM_STRING, "", "", "doc"};
  const SchemaEntry closed{"k", HAPTEL_PARAM_STRING, "", "a", "doc", "a|bb|c"};
  EXPECT_TRUE(allowed_values(open).empty());
  EXPECT_EQ(allowed_values(closed), (std::vector<std::string>{"a", "bb", "c"}));
}

TEST_F(ConfigFiles, ANumberOutsideItsIntervalOrAnIntegerBeyond64BitsIsRefusedNamingTheLine) {
  EXPECT_EQ(error_of(std::string(kMinimal) + "run:\n  log_every: 0\n"),
            file() + ":6: run.log_every: expected a value in [1, 1e6], got '0'");
  EXPECT_EQ(error_of(std::string(kMinimal) + "run:\n  flush_period_s: -1\n"),
            file() + ":6: run.flush_period_s: expected a value in (0, 3600], got '-1'");
  EXPECT_EQ(error_of(std::string(kMinimal) + "run:\n  seed: 99999999999999999999\n"),
            file() + ":6: run.seed: expected an integer of 64 bits, got '99999999999999999999'");
  EXPECT_NE(error_of(kMinimal, {"clutch.release_s=-0.5"}).find("clutch.release_s: expected a value in (0, 10]"),
            std::string::npos);
  EXPECT_EQ(load(std::string(kMinimal) + "run:\n  log_every: 5\n").values.integer("run.log_every"), 5);
}
