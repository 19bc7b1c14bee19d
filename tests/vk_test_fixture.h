// Base fixture for tests that use the Vulkan device: a Context with the
// validation layer on, and a failure if the layer reported anything.
#pragma once

#include <gtest/gtest.h>

#include <memory>

#include "vk/context.h"

namespace hairvk::test {

class VulkanTest : public ::testing::Test {
 protected:
  // Created in the constructor so derived fixtures' members can use ctx().
  VulkanTest() : context_(std::make_unique<vk::Context>(vk::ContextOptions{.validation = true})) {}

  void TearDown() override {
    EXPECT_EQ(context_->validationMessageCount(), 0u)
        << "the validation layer reported problems (stderr lines 'hairvk: validation: ...')";
  }

  vk::Context& ctx() { return *context_; }

 private:
  std::unique_ptr<vk::Context> context_;
};

}  // namespace hairvk::test
