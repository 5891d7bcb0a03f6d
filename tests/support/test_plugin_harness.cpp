// The plug-in harness itself, against the loader's fixture libraries (tests/loader): it refuses what the
// runtime refuses, so a plug-in test that gets past its library is testing a plug-in the runtime would
// load; it passes create() the parameters the runtime would; its host records what it is given.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "plugin_harness.hpp"

namespace {

using haptel_test::BackendInstance;
using haptel_test::BackendLibrary;
using haptel_test::InputLibrary;
using haptel_test::ParamList;
using haptel_test::TestHost;
using ::testing::HasSubstr;

// The reason a library of `Vtable`'s kind at `path` is refused ("" when it is accepted).
template <class Vtable>
std::string refusal(const std::string& path) {
  try {
    const haptel_test::PluginLibrary<Vtable> lib(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(PluginHarness, OpensAWellFormedPluginAndReadsItsSchema) {
  const BackendLibrary lib(HAPTEL_FIXTURE_good);
  EXPECT_EQ(lib.path(), HAPTEL_FIXTURE_good);
  EXPECT_STREQ(lib.descriptor().name, "good_backend");
  EXPECT_STREQ(lib.default_of("gain"), "2.5");
  EXPECT_EQ(lib.default_of("name"), nullptr);  // required
  EXPECT_EQ(lib.default_of("no_such_key"), nullptr);
  EXPECT_NE(lib.vtable().read_state, nullptr);
}

TEST(PluginHarness, RefusesWhatTheRuntimeRefuses) {
  EXPECT_THAT(refusal<haptel_backend_vtable>("/nonexistent/libnothing.so"),
              HasSubstr("dlopen /nonexistent/libnothing.so"));
  EXPECT_THAT(refusal<haptel_backend_vtable>(HAPTEL_FIXTURE_no_entry), HasSubstr("no haptel_plugin_entry"));
  EXPECT_THAT(refusal<haptel_backend_vtable>(HAPTEL_FIXTURE_bad_abi_major), HasSubstr("built for ABI 2.0"));
  EXPECT_THAT(refusal<haptel_backend_vtable>(HAPTEL_FIXTURE_bad_struct_size),
              HasSubstr("sizeof(haptel_robot_state) 99 != " + std::to_string(sizeof(haptel_robot_state))));
  EXPECT_THAT(refusal<haptel_backend_vtable>(HAPTEL_FIXTURE_missing_required_fn),
              HasSubstr("a required function is NULL in the backend vtable"));
  // The reason names the file, for a test that fails on it.
  EXPECT_THAT(refusal<haptel_backend_vtable>(HAPTEL_FIXTURE_no_entry), HasSubstr(HAPTEL_FIXTURE_no_entry));
}

TEST(PluginHarness, RefusesALibraryOfAnotherKind) {
  EXPECT_THAT(refusal<haptel_input_vtable>(HAPTEL_FIXTURE_good),
              HasSubstr("refused as a plug-in of kind input: kind 1, expected 2"));
  EXPECT_THAT(refusal<haptel_haptic_vtable>(HAPTEL_FIXTURE_good), HasSubstr("kind 1, expected 3"));
  EXPECT_THAT(refusal<haptel_backend_vtable>(HAPTEL_FIXTURE_abi_1_0_input), HasSubstr("kind 2, expected 1"));
}

TEST(PluginHarness, AcceptsAnAbi10InputTable) {
  const InputLibrary lib(HAPTEL_FIXTURE_abi_1_0_input);
  EXPECT_EQ(lib.descriptor().abi_minor, 0);
}

TEST(PluginHarness, ParametersAreTheDeclaredOnesWithDefaultsAndNoUnknownKey) {
  const BackendLibrary lib(HAPTEL_FIXTURE_good);
  const auto has = [](const ParamList& p, const std::string& key, const std::string& value) {
    for (uint32_t i = 0; i < p.size(); ++i)
      if (key == p.data()[i].key) return value == p.data()[i].value;
    return false;
  };
  const ParamList defaults(lib.descriptor(), {});
  EXPECT_EQ(defaults.size(), 3u) << "the required 'name' is left out";
  EXPECT_TRUE(has(defaults, "gain", "2.5"));
  EXPECT_TRUE(has(defaults, "throw_in_read", "false"));
  const ParamList set(lib.descriptor(), {{"name", "arm"}, {"gain", "4"}});
  EXPECT_EQ(set.size(), 4u);
  EXPECT_TRUE(has(set, "gain", "4"));
  EXPECT_TRUE(has(set, "name", "arm"));
  EXPECT_THROW(ParamList(lib.descriptor(), {{"gian", "4"}}), std::runtime_error);
}

TEST(PluginHarness, AnInstanceIsCreatedWithItsParametersAndReportsCreateFailures) {
  const BackendLibrary good(HAPTEL_FIXTURE_good);
  BackendInstance b(good, {{"name", "arm"}, {"gain", "4"}});
  ASSERT_TRUE(b.ok()) << b.create_error();
  ASSERT_EQ(b.configure(), HAPTEL_OK);
  EXPECT_EQ(b.info().period_ns, 8000000);
  EXPECT_EQ(b.read_ok().q[0], 4.0);
  BackendInstance throwing(good, {{"name", "arm"}, {"throw_in_read", "true"}});
  haptel_robot_state s;
  EXPECT_EQ(throwing.read(s), HAPTEL_E_INTERNAL);
  EXPECT_EQ(throwing.error(), "exception: boom from read_state");

  const BackendLibrary failing(HAPTEL_FIXTURE_factory_fails);
  const BackendInstance f(failing, {});
  EXPECT_FALSE(f.ok());
  EXPECT_EQ(f.create_status(), HAPTEL_E_CONFIG);
  EXPECT_EQ(f.create_error(), "port: cannot open /dev/does-not-exist");
  EXPECT_EQ(f.error(), f.create_error());
  const BackendLibrary throws(HAPTEL_FIXTURE_throws_in_create);
  EXPECT_EQ(BackendInstance(throws, {}).create_status(), HAPTEL_E_INTERNAL);
}

TEST(PluginHarness, TheHostRecordsTheLogAndServesWhatTheTestSets) {
  TestHost host;
  const haptel_host* h = host.get();
  ASSERT_EQ(h->struct_size, sizeof(haptel_host));
  EXPECT_EQ(h->seed, 1u);
  EXPECT_EQ(h->realtime, 0);
  EXPECT_STREQ(h->out_dir, "");
  EXPECT_EQ(h->now_ns(h->ctx), 0);
  host.set_now_ns(42);
  host.set_out_dir("/tmp/out");
  host.set_realtime(true);
  EXPECT_EQ(h->now_ns(h->ctx), 42);
  EXPECT_STREQ(h->out_dir, "/tmp/out");
  EXPECT_EQ(h->realtime, 1);

  h->log(h->ctx, HAPTEL_LOG_INFO, "p", "connected to 10.0.0.2");
  h->log(h->ctx, HAPTEL_LOG_WARN, "p", "link lost");
  EXPECT_EQ(host.count(HAPTEL_LOG_WARN, "lost"), 1);
  EXPECT_EQ(host.count(HAPTEL_LOG_INFO, "lost"), 0);
  EXPECT_TRUE(host.contains("10.0.0.2"));
  EXPECT_FALSE(host.contains("10.0.0.3"));
  EXPECT_THAT(host.warnings(), ::testing::ElementsAre("link lost"));
  EXPECT_EQ(host.dump(), "[1] p: connected to 10.0.0.2\n[2] p: link lost\n");
  host.set_keep_log(false);
  h->log(h->ctx, HAPTEL_LOG_ERROR, "p", "counted only");
  EXPECT_EQ(host.messages(), 3);
  EXPECT_EQ(host.lines().size(), 2u);
}

}  // namespace
