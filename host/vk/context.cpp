#include "vk/context.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <optional>
#include <tuple>
#include <utility>

#include "errors.h"
#include "vk/loader.h"

namespace hairvk::vk {

std::string resultName(VkResult result) {
  switch (result) {
#define HAIRVK_RESULT(name) \
  case name:                \
    return #name;
    HAIRVK_RESULT(VK_SUCCESS)
    HAIRVK_RESULT(VK_NOT_READY)
    HAIRVK_RESULT(VK_TIMEOUT)
    HAIRVK_RESULT(VK_EVENT_SET)
    HAIRVK_RESULT(VK_EVENT_RESET)
    HAIRVK_RESULT(VK_INCOMPLETE)
    HAIRVK_RESULT(VK_ERROR_OUT_OF_HOST_MEMORY)
    HAIRVK_RESULT(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    HAIRVK_RESULT(VK_ERROR_INITIALIZATION_FAILED)
    HAIRVK_RESULT(VK_ERROR_DEVICE_LOST)
    HAIRVK_RESULT(VK_ERROR_MEMORY_MAP_FAILED)
    HAIRVK_RESULT(VK_ERROR_LAYER_NOT_PRESENT)
    HAIRVK_RESULT(VK_ERROR_EXTENSION_NOT_PRESENT)
    HAIRVK_RESULT(VK_ERROR_FEATURE_NOT_PRESENT)
    HAIRVK_RESULT(VK_ERROR_INCOMPATIBLE_DRIVER)
    HAIRVK_RESULT(VK_ERROR_TOO_MANY_OBJECTS)
    HAIRVK_RESULT(VK_ERROR_FORMAT_NOT_SUPPORTED)
    HAIRVK_RESULT(VK_ERROR_FRAGMENTED_POOL)
    HAIRVK_RESULT(VK_ERROR_UNKNOWN)
    HAIRVK_RESULT(VK_ERROR_OUT_OF_POOL_MEMORY)
    HAIRVK_RESULT(VK_ERROR_INVALID_EXTERNAL_HANDLE)
    HAIRVK_RESULT(VK_ERROR_FRAGMENTATION)
    HAIRVK_RESULT(VK_ERROR_INVALID_OPAQUE_CAPTURE_ADDRESS)
    HAIRVK_RESULT(VK_PIPELINE_COMPILE_REQUIRED)
    HAIRVK_RESULT(VK_ERROR_VALIDATION_FAILED_EXT)
#undef HAIRVK_RESULT
    default:
      return "VkResult " + std::to_string(result);
  }
}

void check(VkResult result, std::string_view call, std::string_view what) {
  if (result == VK_SUCCESS) return;
  std::string message = std::string(call) + " failed: " + resultName(result);
  if (!what.empty()) message += " (" + std::string(what) + ")";
  throw VulkanError(message);
}

std::string formatBytes(uint64_t bytes) {
  static const char* const units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double value = double(bytes);
  size_t unit = 0;
  while (value >= 1024 && unit + 1 < std::size(units)) {
    value /= 1024;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.1f %s", value, units[unit]);
  return text;
}

const char* deviceTypeName(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

std::string versionString(uint32_t version) {
  return std::to_string(VK_API_VERSION_MAJOR(version)) + "." +
         std::to_string(VK_API_VERSION_MINOR(version)) + "." +
         std::to_string(VK_API_VERSION_PATCH(version));
}

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool validationFromEnvironment() {
  const char* value = std::getenv("HAIRVK_VALIDATION");
  return value && std::string_view(value) == "1";
}

bool hasLayer(const char* name) {
  uint32_t count = 0;
  check(vkEnumerateInstanceLayerProperties(&count, nullptr), "vkEnumerateInstanceLayerProperties");
  std::vector<VkLayerProperties> layers(count);
  check(vkEnumerateInstanceLayerProperties(&count, layers.data()),
        "vkEnumerateInstanceLayerProperties");
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return !std::strcmp(l.layerName, name); });
}

bool layerHasExtension(const char* layer, const char* extension) {
  uint32_t count = 0;
  check(vkEnumerateInstanceExtensionProperties(layer, &count, nullptr),
        "vkEnumerateInstanceExtensionProperties");
  std::vector<VkExtensionProperties> extensions(count);
  check(vkEnumerateInstanceExtensionProperties(layer, &count, extensions.data()),
        "vkEnumerateInstanceExtensionProperties");
  return std::any_of(extensions.begin(), extensions.end(), [&](const VkExtensionProperties& e) {
    return !std::strcmp(e.extensionName, extension);
  });
}

// Destroys listDevices()'s instance however it returns.
struct InstanceOwner {
  VkInstance instance = VK_NULL_HANDLE;
  ~InstanceOwner() {
    if (instance) vkDestroyInstance(instance, nullptr);
  }
};

// Loads the Vulkan functions first (vk/loader.h): everything that uses Vulkan
// starts here.
VkInstance createInstance(bool validation, const std::vector<std::string>& requiredExtensions) {
  loadGlobalFunctions();
  uint32_t loaderVersion = VK_API_VERSION_1_0;  // what a loader without the function supports
  if (vkEnumerateInstanceVersion) {
    check(vkEnumerateInstanceVersion(&loaderVersion), "vkEnumerateInstanceVersion");
  }
  if (loaderVersion < VK_API_VERSION_1_1) {
    throw VulkanError("the Vulkan loader supports only Vulkan " + versionString(loaderVersion) +
                      "; hairvk needs 1.1");
  }

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  for (const std::string& extension : requiredExtensions) extensions.push_back(extension.c_str());
  VkValidationFeaturesEXT features{};
  features.sType = VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT;
  const VkValidationFeatureEnableEXT synchronization =
      VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT;
  const void* next = nullptr;
  if (validation) {
    if (!hasLayer(kValidationLayer)) {
      throw VulkanError(
          "validation requested but VK_LAYER_KHRONOS_validation is not installed "
          "(Debian: vulkan-validationlayers)");
    }
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    // Missing barriers are the commonest compute bug; catch them too.
    if (layerHasExtension(kValidationLayer, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME)) {
      extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
      features.enabledValidationFeatureCount = 1;
      features.pEnabledValidationFeatures = &synchronization;
      next = &features;
    }
  }

  VkApplicationInfo app{};
  app.sType = VK_STRUCTURE_TYPE_APPLICATION_INFO;
  app.pApplicationName = "hairvk";
  app.pEngineName = "hairvk";
  app.apiVersion = std::min<uint32_t>(loaderVersion, VK_API_VERSION_1_3);
  VkInstanceCreateInfo info{};
  info.sType = VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO;
  info.pNext = next;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = uint32_t(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = uint32_t(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  VkResult result = vkCreateInstance(&info, nullptr, &instance);
  if (result == VK_ERROR_INCOMPATIBLE_DRIVER) {
    throw VulkanError(
        "vkCreateInstance failed: VK_ERROR_INCOMPATIBLE_DRIVER (no Vulkan driver is installed; "
        "Debian: mesa-vulkan-drivers provides the lavapipe CPU device)");
  }
  check(result, "vkCreateInstance");
  try {
    loadInstanceFunctions(instance);
  } catch (const VulkanError&) {
    // It heads the instance list, so it is loaded unless the loader lacks it too.
    if (vkDestroyInstance) vkDestroyInstance(instance, nullptr);
    throw;
  }
  return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  uint32_t count = 0;
  check(vkEnumeratePhysicalDevices(instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> devices(count);
  check(vkEnumeratePhysicalDevices(instance, &count, devices.data()), "vkEnumeratePhysicalDevices");
  devices.resize(count);
  if (devices.empty()) {
    throw VulkanError("no Vulkan device found (a driver is installed but reports no device)");
  }
  return devices;
}

std::vector<VkQueueFamilyProperties> queueFamilies(VkPhysicalDevice device) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(device, &count, families.data());
  return families;
}

// The first queue family that can run compute work.
std::optional<uint32_t> computeQueueFamily(const std::vector<VkQueueFamilyProperties>& families) {
  for (uint32_t i = 0; i < families.size(); ++i) {
    if (families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) return i;
  }
  return std::nullopt;
}

DeviceInfo describe(VkPhysicalDevice device, uint32_t index) {
  VkPhysicalDeviceProperties properties;
  vkGetPhysicalDeviceProperties(device, &properties);
  VkPhysicalDeviceFeatures features;
  vkGetPhysicalDeviceFeatures(device, &features);

  DeviceInfo info;
  info.index = index;
  info.name = properties.deviceName;
  info.type = properties.deviceType;
  info.apiVersion = properties.apiVersion;
  info.float64 = features.shaderFloat64;
  info.int64 = features.shaderInt64;
  info.driver = "driver version " + std::to_string(properties.driverVersion);
  if (properties.apiVersion < VK_API_VERSION_1_1) {
    info.unusableReason = "supports only Vulkan " + versionString(properties.apiVersion);
    return info;
  }

  VkPhysicalDeviceSubgroupProperties subgroup{};
  subgroup.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES;
  VkPhysicalDeviceDriverProperties driver{};
  driver.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES;
  if (properties.apiVersion >= VK_API_VERSION_1_2) subgroup.pNext = &driver;
  VkPhysicalDeviceProperties2 properties2{};
  properties2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2;
  properties2.pNext = &subgroup;
  vkGetPhysicalDeviceProperties2(device, &properties2);
  info.subgroupSize = subgroup.subgroupSize;
  if (properties.apiVersion >= VK_API_VERSION_1_2) {
    info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
    VkPhysicalDeviceBufferDeviceAddressFeatures address{};
    address.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_BUFFER_DEVICE_ADDRESS_FEATURES;
    VkPhysicalDeviceFeatures2 features2{};
    features2.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2;
    features2.pNext = &address;
    vkGetPhysicalDeviceFeatures2(device, &features2);
    info.bufferDeviceAddress = address.bufferDeviceAddress == VK_TRUE && vkGetBufferDeviceAddress != nullptr;
  }
  if (!computeQueueFamily(queueFamilies(device))) info.unusableReason = "has no compute queue";
  return info;
}

// Lower is better: what automatic choice prefers.
int typeRank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
    default: return 4;
  }
}

std::vector<DeviceInfo> describeAll(const std::vector<VkPhysicalDevice>& devices) {
  std::vector<DeviceInfo> infos;
  for (uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
  DeviceInfo* best = nullptr;
  for (DeviceInfo& info : infos) {
    if (info.unusableReason.empty() && (!best || typeRank(info.type) < typeRank(best->type))) {
      best = &info;
    }
  }
  if (best) best->automaticChoice = true;
  return infos;
}

std::string deviceList(const std::vector<DeviceInfo>& infos) {
  std::string list;
  for (const DeviceInfo& info : infos) {
    list += "\n  " + std::to_string(info.index) + ": " + info.name + " (" +
            deviceTypeName(info.type) + ")";
    if (!info.unusableReason.empty()) list += " unusable: " + info.unusableReason;
  }
  return list;
}

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return text;
}

constexpr const char* kInjectVariable = "HAIRVK_INJECT_VK_ERROR";

// HAIRVK_INJECT_VK_ERROR's "<n>:<result>", strictly: a typo must not pass
// as a test that injected nothing.
std::pair<uint64_t, VkResult> injectedFaultFromEnvironment() {
  const char* value = std::getenv(kInjectVariable);
  if (!value) return {0, VK_SUCCESS};
  const std::string text = value;
  const size_t colon = text.find(':');
  uint64_t submission = 0;
  const char* digitsEnd = text.data() + (colon == std::string::npos ? text.size() : colon);
  const auto parsed = std::from_chars(text.data(), digitsEnd, submission);
  const std::string kind = colon == std::string::npos ? "" : text.substr(colon + 1);
  const VkResult result = kind == "device-lost"            ? VK_ERROR_DEVICE_LOST
                          : kind == "out-of-device-memory" ? VK_ERROR_OUT_OF_DEVICE_MEMORY
                                                           : VK_SUCCESS;
  if (parsed.ec != std::errc() || parsed.ptr != digitsEnd || submission == 0 || result == VK_SUCCESS) {
    throw InputError(std::string(kInjectVariable) + "='" + text +
                     "': expected <n>:device-lost or <n>:out-of-device-memory, n >= 1 the queue submission to fail");
  }
  return {submission, result};
}

const DeviceInfo& select(const std::vector<DeviceInfo>& infos, const std::string& selector) {
  const DeviceInfo* chosen = nullptr;
  if (selector.empty()) {
    for (const DeviceInfo& info : infos) {
      if (info.automaticChoice) chosen = &info;
    }
    if (!chosen) throw VulkanError("no usable Vulkan device; devices:" + deviceList(infos));
    return *chosen;
  }
  const auto isDigit = [](unsigned char c) { return std::isdigit(c) != 0; };
  if (std::all_of(selector.begin(), selector.end(), isDigit)) {
    size_t index = 0;
    const char* end = selector.data() + selector.size();
    if (std::from_chars(selector.data(), end, index).ptr == end && index < infos.size()) {
      chosen = &infos[index];
    }
  } else {
    for (const DeviceInfo& info : infos) {
      if (!chosen && lowercase(info.name).find(lowercase(selector)) != std::string::npos) {
        chosen = &info;
      }
    }
  }
  if (!chosen) {
    throw VulkanError("no Vulkan device matches '" + selector + "'; devices:" + deviceList(infos));
  }
  if (!chosen->unusableReason.empty()) {
    throw VulkanError("Vulkan device " + std::to_string(chosen->index) + " (" + chosen->name +
                      ") " + chosen->unusableReason);
  }
  return *chosen;
}

}  // namespace

std::vector<DeviceInfo> listDevices() {
  InstanceOwner owner{createInstance(false, {})};
  return describeAll(physicalDevices(owner.instance));
}

Context::Context(const ContextOptions& options) {
  try {
    create(options);
  } catch (...) {
    destroy();
    throw;
  }
}

namespace {
std::atomic<bool> gAbandonedWorkMayStillRun{false};
}  // namespace

bool abandonedWorkMayStillRun() { return gAbandonedWorkMayStillRun.load(); }

bool Context::waitForAbandonedWork(std::chrono::milliseconds timeout) {
  if (abandonedFences_.empty()) return true;
  const auto nanoseconds = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout);
  const VkResult result = vkWaitForFences(device_, uint32_t(abandonedFences_.size()), abandonedFences_.data(),
                                          VK_TRUE, uint64_t(nanoseconds.count()));
  if (result != VK_SUCCESS) return false;
  abandonedFences_.clear();  // still leaked with the rest of a broken context's objects
  return true;
}

Context::~Context() {
  if (broken_) {
    // Its objects are leaked (the device may still use them); what is left
    // to decide is whether the process may run exit's destructors.
    if (!waitForAbandonedWork(kAbandonedWorkGrace)) gAbandonedWorkMayStillRun.store(true);
    return;
  }
  destroy();
  if (validationMessages_ > 0) {
    std::fprintf(stderr, "hairvk: validation: %zu message(s) in total\n",
                 size_t(validationMessages_));
  }
}

void Context::create(const ContextOptions& options) {
  std::tie(faultySubmission_, injectedResult_) = injectedFaultFromEnvironment();
  const bool validation = options.validation || validationFromEnvironment();
  instance_ = createInstance(validation, options.instanceExtensions);

  if (validation) {
    auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
    setObjectName_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
    if (!createMessenger || !setObjectName_) {
      throw VulkanError("VK_EXT_debug_utils is enabled but its functions are missing");
    }
    VkDebugUtilsMessengerCreateInfoEXT info{};
    info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT;
    info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                           VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                       VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    info.pfnUserCallback = &Context::onValidationMessage;
    info.pUserData = this;
    check(createMessenger(instance_, &info, nullptr, &messenger_),
          "vkCreateDebugUtilsMessengerEXT");
  }

  const std::vector<VkPhysicalDevice> devices = physicalDevices(instance_);
  info_ = select(describeAll(devices), options.deviceSelector);
  physicalDevice_ = devices[info_.index];
  vkGetPhysicalDeviceProperties(physicalDevice_, &properties_);
  vkGetPhysicalDeviceMemoryProperties(physicalDevice_, &memory_);
  const std::vector<VkQueueFamilyProperties> families = queueFamilies(physicalDevice_);
  queueFamily_ = *computeQueueFamily(families);  // select() took only devices that have one
  if (options.canPresent) {
    const auto presents = [&](uint32_t i) {
      const VkQueueFlags needed = VK_QUEUE_COMPUTE_BIT | VK_QUEUE_GRAPHICS_BIT;
      return (families[i].queueFlags & needed) == needed && options.canPresent(instance_, physicalDevice_, i);
    };
    uint32_t family = 0;
    while (family < families.size() && !presents(family)) ++family;
    if (family == families.size()) {
      throw VulkanError("Vulkan device " + std::to_string(info_.index) + " (" + info_.name +
                        ") has no queue that can compute, draw and present to this display");
    }
    queueFamily_ = family;
  }
  timestampValidBits_ = families[queueFamily_].timestampValidBits;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queueInfo{};
  queueInfo.sType = VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO;
  queueInfo.queueFamilyIndex = queueFamily_;
  queueInfo.queueCount = 1;
  queueInfo.pQueuePriorities = &priority;
  VkPhysicalDeviceFeatures features{};
  features.shaderFloat64 = info_.float64;
  features.shaderInt64 = info_.int64;
  std::vector<const char*> deviceExtensions;
  for (const std::string& extension : options.deviceExtensions) deviceExtensions.push_back(extension.c_str());
  VkDeviceCreateInfo deviceInfo{};
  deviceInfo.sType = VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO;
  deviceInfo.enabledExtensionCount = uint32_t(deviceExtensions.size());
  deviceInfo.ppEnabledExtensionNames = deviceExtensions.data();
  deviceInfo.queueCreateInfoCount = 1;
  deviceInfo.pQueueCreateInfos = &queueInfo;
  deviceInfo.pEnabledFeatures = &features;
  VkPhysicalDeviceBufferDeviceAddressFeatures address{};
  address.sType = VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_BUFFER_DEVICE_ADDRESS_FEATURES;
  address.bufferDeviceAddress = VK_TRUE;
  if (info_.bufferDeviceAddress) deviceInfo.pNext = &address;
  check(vkCreateDevice(physicalDevice_, &deviceInfo, nullptr, &device_), "vkCreateDevice",
        info_.name);
  vkGetDeviceQueue(device_, queueFamily_, 0, &queue_);

  VkCommandPoolCreateInfo poolInfo{};
  poolInfo.sType = VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO;
  poolInfo.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
  poolInfo.queueFamilyIndex = queueFamily_;
  check(vkCreateCommandPool(device_, &poolInfo, nullptr, &commandPool_), "vkCreateCommandPool");
  VkPipelineCacheCreateInfo cacheInfo{};
  cacheInfo.sType = VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO;
  check(vkCreatePipelineCache(device_, &cacheInfo, nullptr, &pipelineCache_),
        "vkCreatePipelineCache");
}

void Context::destroy() {
  if (device_) {
    // Bounded, as every run waited for its work; a failure here changes nothing.
    (void)vkDeviceWaitIdle(device_);
    if (pipelineCache_) vkDestroyPipelineCache(device_, pipelineCache_, nullptr);
    if (commandPool_) vkDestroyCommandPool(device_, commandPool_, nullptr);
    vkDestroyDevice(device_, nullptr);
  }
  if (messenger_) {
    auto destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroyMessenger) destroyMessenger(instance_, messenger_, nullptr);
  }
  if (instance_) vkDestroyInstance(instance_, nullptr);
}

VkResult Context::injectedSubmitResult() {
  return ++submissions_ == faultySubmission_ ? injectedResult_ : VK_SUCCESS;
}

void Context::setObjectName(VkObjectType type, uint64_t handle, const std::string& name) const {
  if (!setObjectName_) return;
  VkDebugUtilsObjectNameInfoEXT info{};
  info.sType = VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT;
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = name.c_str();
  check(setObjectName_(device_, &info), "vkSetDebugUtilsObjectNameEXT", name);
}

VKAPI_ATTR VkBool32 VKAPI_CALL Context::onValidationMessage(
    VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* self) {
  ++static_cast<Context*>(self)->validationMessages_;
  std::fprintf(stderr, "hairvk: validation: %s\n", data->pMessage);
  return VK_FALSE;  // the spec requires applications to return false
}

}  // namespace hairvk::vk
