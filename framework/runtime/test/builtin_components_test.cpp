#include <gtest/gtest.h>

#include "framework/runtime/builtin_components.hpp"
#include "framework/runtime/chain_deployment.hpp"
#include "framework/runtime/runtime.hpp"

namespace hitch::rt {
namespace {

TEST(ChainDeploymentTest, TenComponentChainRunsInOrderEveryTick) {
  const DeploymentResult parsed = parse_deployment(chain_deployment_yaml(10, 1000, false), "chain");
  ASSERT_TRUE(parsed.deployment) << config::join_errors(parsed.errors);
  ComponentRegistry registry;
  register_builtin_components(registry);
  BuildResult built = Runtime::build(*parsed.deployment, registry);
  ASSERT_TRUE(built.runtime) << config::join_errors(built.errors);
  ASSERT_TRUE(built.runtime->activate());
  built.runtime->run_lockstep(5);
  CounterSample last;
  static_cast<CounterRelay&>(built.runtime->component(9)).out.read_latest(last);
  EXPECT_EQ(last.count, 5u + 9u);  // the source's fifth count, plus one per relay, same tick
  EXPECT_EQ(last.release_ns, 4'000'000);
}

}  // namespace
}  // namespace hitch::rt
