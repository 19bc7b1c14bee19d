// The Vulkan host core on whatever device automatic choice picks (lavapipe
// here), with the validation layer on.
#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include "embedded_shaders.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/kernel.h"
#include "vk_test_fixture.h"

namespace hairvk::vk {
namespace {

using test::VulkanTest;

// Matches the push-constant block of shaders/kernels/selftest_saxpy.comp.
struct SaxpyPush {
  float a;
  uint32_t n;
};

constexpr uint32_t kLocalSize = 64;
constexpr float kOffset = 0.5f;

Kernel makeSaxpy(Context& ctx) {
  return Kernel(ctx, "selftest_saxpy", embeddedShader("selftest_saxpy"), 2, sizeof(SaxpyPush),
                {{0, kLocalSize}, {1, std::bit_cast<uint32_t>(kOffset)}});
}

// x = 0, 1, 2, ...; y = n, n-1, ...: y' = 2x + y + 0.5 is exact in float.
struct SaxpyData {
  std::vector<float> x, y;
  explicit SaxpyData(uint32_t n) : x(n), y(n) {
    for (uint32_t i = 0; i < n; ++i) {
      x[i] = float(i);
      y[i] = float(n - i);
    }
  }
  std::vector<float> expected(float a) const {
    std::vector<float> result(x.size());
    for (size_t i = 0; i < x.size(); ++i) result[i] = a * x[i] + y[i] + kOffset;
    return result;
  }
};

template <class Call>
std::string errorMessage(Call call) {
  try {
    call();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "(no exception)";
}

TEST_F(VulkanTest, CreatesADeviceWithValidation) {
  EXPECT_TRUE(ctx().validationEnabled());
  EXPECT_FALSE(ctx().deviceInfo().name.empty());
  EXPECT_EQ(ctx().deviceInfo().name, ctx().properties().deviceName);
  EXPECT_GT(ctx().subgroupSize(), 0u);
  EXPECT_GT(ctx().limits().maxStorageBufferRange, 0u);
  EXPECT_GT(ctx().memoryProperties().memoryHeapCount, 0u);
  EXPECT_NE(ctx().device(), VK_NULL_HANDLE);
}

TEST_F(VulkanTest, ListDevicesMarksTheAutomaticChoice) {
  const std::vector<DeviceInfo> devices = listDevices();
  ASSERT_FALSE(devices.empty());
  int chosen = 0;
  for (const DeviceInfo& device : devices) {
    if (device.automaticChoice) {
      ++chosen;
      EXPECT_EQ(device.name, ctx().deviceInfo().name);
    }
  }
  EXPECT_EQ(chosen, 1);
}

TEST_F(VulkanTest, SelectsDevicesByIndexAndByName) {
  const DeviceInfo& automatic = ctx().deviceInfo();
  Context byIndex({.deviceSelector = std::to_string(automatic.index)});
  EXPECT_EQ(byIndex.deviceInfo().name, automatic.name);
  std::string lowerName = automatic.name.substr(0, 4);
  for (char& c : lowerName) c = char(std::tolower(static_cast<unsigned char>(c)));
  Context byName({.deviceSelector = lowerName});
  EXPECT_EQ(byName.deviceInfo().index, automatic.index);
}

TEST_F(VulkanTest, BadDeviceSelectorListsTheDevices) {
  for (const std::string selector : {"no-such-device", "99"}) {
    const std::string message = errorMessage([&] { Context({.deviceSelector = selector}); });
    EXPECT_NE(message.find("no Vulkan device matches '" + selector + "'"), std::string::npos)
        << message;
    EXPECT_NE(message.find(ctx().deviceInfo().name), std::string::npos) << message;
  }
}

TEST_F(VulkanTest, BufferRoundTrips) {
  std::vector<uint32_t> values(1000);
  std::iota(values.begin(), values.end(), 7u);
  for (MemoryKind memory : {MemoryKind::HostVisible, MemoryKind::DeviceLocal}) {
    Buffer buffer(ctx(), "round trip", values.size() * sizeof(uint32_t), memory);
    buffer.upload(values);
    EXPECT_EQ(buffer.download<uint32_t>(values.size()), values);

    const std::vector<uint32_t> patch = {1, 2, 3};
    buffer.upload(patch, 10 * sizeof(uint32_t));
    EXPECT_EQ(buffer.download<uint32_t>(3, 10 * sizeof(uint32_t)), patch);

    buffer.fill(0xdeadbeef);
    EXPECT_EQ(buffer.download<uint32_t>(values.size()), std::vector<uint32_t>(1000, 0xdeadbeef));
  }
}

TEST_F(VulkanTest, CopiesBetweenBuffers) {
  const std::vector<uint32_t> values = {1, 2, 3, 4};
  Buffer src(ctx(), "copy source", 16), dst(ctx(), "copy destination", 16);
  src.upload(values);
  dst.upload(std::vector<uint32_t>(4, 0));
  ctx().run([&](CommandList& cmd) { cmd.copy(src, dst, 8, 4, 8); });
  EXPECT_EQ(dst.download<uint32_t>(4), (std::vector<uint32_t>{0, 0, 2, 3}));
}

TEST_F(VulkanTest, OutOfRangeTransfersThrow) {
  Buffer buffer(ctx(), "small", 8);
  const std::vector<uint32_t> three = {1, 2, 3};
  const std::string message = errorMessage([&] { buffer.upload(three); });
  EXPECT_NE(message.find("overruns buffer 'small'"), std::string::npos) << message;
}

TEST_F(VulkanTest, OversizeBufferNamesBufferSizeAndLimit) {
  const VkDeviceSize limit = ctx().limits().maxStorageBufferRange;
  const std::string message = errorMessage([&] { Buffer(ctx(), "huge", limit + 1); });
  EXPECT_NE(message.find("'huge'"), std::string::npos) << message;
  EXPECT_NE(message.find(std::to_string(limit + 1)), std::string::npos) << message;
  EXPECT_NE(message.find("maxStorageBufferRange"), std::string::npos) << message;
}

TEST_F(VulkanTest, SaxpyUsesSpecializationAndPushConstants) {
  const uint32_t n = 1000;  // not a multiple of the workgroup size
  const SaxpyData data(n);
  Kernel saxpy = makeSaxpy(ctx());
  Buffer x(ctx(), "x", n * sizeof(float)), y(ctx(), "y", n * sizeof(float));
  x.upload(data.x);
  y.upload(data.y);
  const SaxpyPush push{2.0f, n};
  ctx().run([&](CommandList& cmd) {
    cmd.dispatch(saxpy, {&x, &y}, pushConstants(push), groupCountFor(n, kLocalSize));
  });
  EXPECT_EQ(y.download<float>(n), data.expected(2.0f));
}

TEST_F(VulkanTest, ZeroSizeBuffersAreBindable) {
  Kernel saxpy = makeSaxpy(ctx());
  Buffer x(ctx(), "empty x", 0), y(ctx(), "empty y", 0);
  EXPECT_EQ(x.size(), 0u);
  const SaxpyPush push{2.0f, 0};
  ctx().run([&](CommandList& cmd) { cmd.dispatch(saxpy, {&x, &y}, pushConstants(push), 1); });
}

TEST_F(VulkanTest, DispatchesIndirectlyFromArgumentsAKernelWrote) {
  const uint32_t n = 1000;
  const SaxpyData data(n);
  Kernel saxpy = makeSaxpy(ctx());
  Kernel writeArgs(ctx(), "selftest_dispatch_args", embeddedShader("selftest_dispatch_args"), 1,
                   2 * sizeof(uint32_t));
  Buffer args(ctx(), "dispatch args", 3 * sizeof(uint32_t), MemoryKind::DeviceLocal,
              BufferUsage::StorageAndIndirectArgs);
  Buffer x(ctx(), "x", n * sizeof(float)), y(ctx(), "y", n * sizeof(float));
  x.upload(data.x);
  y.upload(data.y);
  const uint32_t argsPush[2] = {n, kLocalSize};
  const SaxpyPush push{3.0f, n};
  ctx().run([&](CommandList& cmd) {
    cmd.dispatch(writeArgs, {&args}, pushConstants(argsPush), 1);
    cmd.barrier();
    cmd.dispatchIndirect(saxpy, {&x, &y}, pushConstants(push), args);
  });
  const std::vector<uint32_t> expectedArgs = {groupCountFor(n, kLocalSize), 1, 1};
  EXPECT_EQ(args.download<uint32_t>(3), expectedArgs);
  EXPECT_EQ(y.download<float>(n), data.expected(3.0f));
}

TEST_F(VulkanTest, TimestampsAreLabelledAndNonNegative) {
  const uint32_t n = 1 << 16;
  Kernel saxpy = makeSaxpy(ctx());
  Buffer x(ctx(), "x", n * sizeof(float)), y(ctx(), "y", n * sizeof(float));
  const SaxpyPush push{1.0f, n};
  const StageTimings timings = ctx().run([&](CommandList& cmd) {
    cmd.fill(x, 0);
    cmd.fill(y, 0);
    cmd.timestamp("clear");
    cmd.barrier();
    cmd.dispatch(saxpy, {&x, &y}, pushConstants(push), groupCountFor(n, kLocalSize));
    cmd.timestamp("saxpy");
  });
  if (!ctx().hasTimestamps()) {
    EXPECT_TRUE(timings.empty());
    GTEST_SKIP() << "the device has no timestamps";
  }
  ASSERT_EQ(timings.size(), 2u);
  EXPECT_EQ(timings[0].first, "clear");
  EXPECT_EQ(timings[1].first, "saxpy");
  for (const auto& [label, milliseconds] : timings) {
    EXPECT_GE(milliseconds, 0.0) << label;
    EXPECT_LT(milliseconds, 60'000.0) << label;
  }
}

TEST_F(VulkanTest, MisuseIsReportedBeforeSubmission) {
  Kernel saxpy = makeSaxpy(ctx());
  Buffer x(ctx(), "x", 16);
  const SaxpyPush push{1.0f, 4};
  EXPECT_THROW(ctx().run([&](CommandList& cmd) {
    cmd.dispatch(saxpy, {&x}, pushConstants(push), 1);
  }),
               std::invalid_argument);
  EXPECT_THROW(ctx().run([&](CommandList& cmd) {
    cmd.dispatch(saxpy, {&x, &x}, pushConstants(push.a), 1);
  }),
               std::invalid_argument);
  EXPECT_THROW(ctx().run([&](CommandList& cmd) {
    cmd.dispatchIndirect(saxpy, {&x, &x}, pushConstants(push), x);
  }),
               std::invalid_argument);
  EXPECT_THROW(Kernel(ctx(), "bad push", embeddedShader("selftest_saxpy"), 2, 6),
               std::invalid_argument);
  const std::string message = errorMessage([] { embeddedShader("no_such_kernel"); });
  EXPECT_NE(message.find("'no_such_kernel'"), std::string::npos) << message;
}

// An Addressed buffer (a model array read by address) is bound only to a
// kernel built for that (vk::ModelArrays::ByAddress), which gets the
// buffer's address record in its place; a bound-array kernel refuses it
// by name before anything is submitted. Its contents round-trip as any
// buffer's.
TEST_F(VulkanTest, AddressedBuffersBindOnlyToKernelsReadingByAddress) {
  if (!ctx().hasBufferDeviceAddress()) GTEST_SKIP() << "no bufferDeviceAddress on " << ctx().deviceInfo().name;
  Kernel saxpy = makeSaxpy(ctx());
  Buffer x(ctx(), "addressed x", 16, MemoryKind::DeviceLocal, BufferUsage::Addressed), y(ctx(), "y", 16);
  const std::vector<float> values{1, 2, 3, 4};
  x.upload(values);
  EXPECT_EQ(x.download<float>(4), values);
  EXPECT_EQ(x.addressRecord().size(), kAddressRecordBytes);
  EXPECT_THROW(y.addressRecord(), std::logic_error);
  const SaxpyPush push{1.0f, 4};
  const std::string message = errorMessage([&] {
    ctx().run([&](CommandList& cmd) { cmd.dispatch(saxpy, {&x, &y}, pushConstants(push), 1); });
  });
  EXPECT_EQ(message, "kernel 'selftest_saxpy' binds buffer 'addressed x', which is read by address, but reads its model "
                     "arrays bound");
}

// A kernel's texel bindings take only StorageAndTexel buffers (their
// texel view), refused by name before submission otherwise; such a buffer
// is a whole number of RGBA32UI texels and still a storage buffer.
TEST_F(VulkanTest, TexelBindingsTakeOnlyBuffersWithTexelViews) {
  // The traversal built to read its nodes (binding 0) as texels.
  const std::span<const uint32_t> spirv = embeddedShader("trace_rays__model_reads_texel");
  constexpr uint32_t kTracePushBytes = 12;
  Kernel trace(ctx(), "trace_rays", spirv, 5, kTracePushBytes, {{0, 64}}, ModelArrays::Bound, {0});
  EXPECT_TRUE(trace.texelBinding(0));
  EXPECT_FALSE(trace.texelBinding(1));
  EXPECT_THROW(Kernel(ctx(), "past its bindings", spirv, 5, kTracePushBytes, {}, ModelArrays::Bound, {5}),
               std::invalid_argument);
  Buffer texels(ctx(), "texels", 32, MemoryKind::DeviceLocal, BufferUsage::StorageAndTexel), x(ctx(), "x", 16);
  EXPECT_NE(texels.texelView(), VK_NULL_HANDLE);
  EXPECT_EQ(x.texelView(), VK_NULL_HANDLE);
  const std::vector<float> values{1, 2, 3, 4, 5, 6, 7, 8};
  texels.upload(values);
  EXPECT_EQ(texels.download<float>(8), values);
  const std::string message =
      errorMessage([&] { Buffer(ctx(), "odd texels", 20, MemoryKind::DeviceLocal, BufferUsage::StorageAndTexel); });
  EXPECT_EQ(message, "buffer 'odd texels' of 20 bytes is read as texels of 16 bytes, so needs a multiple of that");
  const std::array<uint32_t, 3> push{0, 0, 0};
  const std::string refused = errorMessage([&] {
    ctx().run([&](CommandList& cmd) { cmd.dispatch(trace, {&x, &x, &x, &x, &x}, pushConstants(push), 1); });
  });
  EXPECT_EQ(refused, "kernel 'trace_rays' reads buffer 'x' as texels, but it has no texel view "
                     "(BufferUsage::StorageAndTexel)");
}

TEST(VulkanCore, GroupCountRoundsUp) {
  EXPECT_EQ(groupCountFor(0, 64), 0u);
  EXPECT_EQ(groupCountFor(64, 64), 1u);
  EXPECT_EQ(groupCountFor(65, 64), 2u);
  EXPECT_EQ(groupCountFor(0xffffffffu, 64), 0x4000000u);
}

TEST(VulkanCore, BuffersAtBindingsPlacesEachAtItsBindingAndRefusesGapsAndRepeats) {
  // Only addresses are placed; nothing is dereferenced.
  const Buffer* a = reinterpret_cast<const Buffer*>(uintptr_t(0x10));
  const Buffer* b = reinterpret_cast<const Buffer*>(uintptr_t(0x20));
  const Buffer* c = reinterpret_cast<const Buffer*>(uintptr_t(0x30));
  EXPECT_EQ(buffersAtBindings(3, {{2, c}, {0, a}, {1, b}}), (std::vector<const Buffer*>{a, b, c}));
  EXPECT_THROW(buffersAtBindings(3, {{0, a}, {2, c}}), std::logic_error);          // binding 1 left out
  EXPECT_THROW(buffersAtBindings(2, {{0, a}, {0, b}}), std::logic_error);          // binding 0 twice
  EXPECT_THROW(buffersAtBindings(2, {{0, a}, {2, b}}), std::logic_error);          // out of range
  EXPECT_THROW(buffersAtBindings(2, {{0, a}, {1, nullptr}}), std::logic_error);    // no buffer
}

// Not a VulkanTest: this context is meant to collect a message.
TEST(VulkanCore, ValidationMessagesAreCounted) {
  Context ctx({.validation = true});
  std::fprintf(stderr, "(the next validation message is provoked on purpose)\n");
  VkBufferCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO;
  info.size = 16;
  info.usage = 0;  // invalid: a buffer needs at least one usage
  VkBuffer buffer = VK_NULL_HANDLE;
  const VkResult result = vkCreateBuffer(ctx.device(), &info, nullptr, &buffer);
  EXPECT_GT(ctx.validationMessageCount(), 0u);
  if (result == VK_SUCCESS) vkDestroyBuffer(ctx.device(), buffer, nullptr);
}

TEST(VulkanCore, SubmissionTimeoutThrowsAndBreaksTheContext) {
  Context ctx({.validation = true});
  Kernel spin(ctx, "selftest_spin", embeddedShader("selftest_spin"), 1, sizeof(uint32_t));
  Buffer state(ctx, "spin state", sizeof(uint32_t));
  const uint32_t steps = 50'000;
  const uint32_t groups = 128;  // about 140 ms on lavapipe
  const std::string message = errorMessage([&] {
    ctx.run([&](CommandList& cmd) { cmd.dispatch(spin, {&state}, pushConstants(steps), groups); },
            std::chrono::milliseconds(1));
  });
  EXPECT_NE(message.find("did not finish within 1 ms"), std::string::npos) << message;
  EXPECT_TRUE(ctx.isBroken());
  EXPECT_THROW(ctx.run([](CommandList&) {}), VulkanError);
  // The spin still runs (lavapipe may still be compiling it); exit's static
  // destructors must not run under it (a crash at exit about one run in
  // five under load before this wait).
  EXPECT_TRUE(ctx.waitForAbandonedWork(std::chrono::seconds(120)));
}

// The product's side of that race: a broken context destroyed while the
// work it gave up on still runs, beyond kAbandonedWorkGrace, marks the
// process, so that hairvk's main() leaves with _Exit instead of running
// exit's static destructors. In a child process (a death test), which
// leaves the spin running.
TEST(VulkanCoreDeathTest, ContextDestroyedWhileItsWorkStillRunsMarksTheProcess) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        {
          Context ctx;
          Kernel spin(ctx, "selftest_spin", embeddedShader("selftest_spin"), 1, sizeof(uint32_t));
          Buffer state(ctx, "spin state", sizeof(uint32_t));
          // About 140 ms per 128 groups of 50,000 steps on lavapipe (which
          // caps steps at 65535): 128 times that, several times the grace.
          try {
            ctx.run([&](CommandList& cmd) { cmd.dispatch(spin, {&state}, pushConstants(50'000u), 128 * 128); },
                    std::chrono::milliseconds(1));
          } catch (const VulkanError&) {
          }
          std::fprintf(stderr, "before: %d\n", int(abandonedWorkMayStillRun()));
        }
        std::fprintf(stderr, "after: %d\n", int(abandonedWorkMayStillRun()));
        std::fflush(stderr);
        std::_Exit(0);
      },
      testing::ExitedWithCode(0), "before: 0\nafter: 1");
}

// The loader is opened once per process, so this runs where it was not yet:
// a "threadsafe" death test re-runs the test binary for its statement.
// Without the loader, listDevices() and Context throw VulkanError naming it;
// a failed load is retried in full, so Vulkan works once the loader is back.
TEST(VulkanLoaderDeathTest, MissingLoaderThrowsAndIsRetried) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const auto printVulkanError = [](const char* label, const std::function<void()>& useVulkan) {
    try {
      useVulkan();
    } catch (const VulkanError& error) {
      std::fprintf(stderr, "%s: %s\n", label, error.what());
    }
  };
  EXPECT_EXIT(
      {
        setenv("HAIRVK_VULKAN_LOADER", "/nonexistent/libvulkan.so.1", 1);
        printVulkanError("listDevices", [] { listDevices(); });
        printVulkanError("Context", [] { Context{}; });
        unsetenv("HAIRVK_VULKAN_LOADER");
        std::exit(listDevices().empty() ? 1 : 0);
      },
      testing::ExitedWithCode(0),
      "listDevices: cannot load the Vulkan loader \\(/nonexistent/libvulkan.so.1: .*\\); "
      "install the Debian package libvulkan1.*Context: cannot load the Vulkan loader");
}

TEST(VulkanCore, MissingDriverIsReported) {
  // The loader reads these when creating an instance; point them nowhere.
  setenv("VK_ICD_FILENAMES", "/nonexistent/icd.json", 1);
  setenv("VK_DRIVER_FILES", "/nonexistent/icd.json", 1);
  const std::string message = errorMessage([] { Context{}; });
  unsetenv("VK_ICD_FILENAMES");
  unsetenv("VK_DRIVER_FILES");
  EXPECT_NE(message.find("no Vulkan driver"), std::string::npos) << message;
}

}  // namespace
}  // namespace hairvk::vk
