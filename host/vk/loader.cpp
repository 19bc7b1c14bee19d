#include "vk/loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <mutex>
#include <string>

#include "vk/context.h"

#define HAIRVK_VK_DEFINE_FUNCTION(name) PFN_##name name = nullptr;
PFN_vkGetInstanceProcAddr vkGetInstanceProcAddr = nullptr;
PFN_vkEnumerateInstanceVersion vkEnumerateInstanceVersion = nullptr;
PFN_vkGetBufferDeviceAddress vkGetBufferDeviceAddress = nullptr;
HAIRVK_VK_GLOBAL_FUNCTIONS(HAIRVK_VK_DEFINE_FUNCTION)
HAIRVK_VK_INSTANCE_FUNCTIONS(HAIRVK_VK_DEFINE_FUNCTION)
HAIRVK_VK_DEVICE_FUNCTIONS(HAIRVK_VK_DEFINE_FUNCTION)
#undef HAIRVK_VK_DEFINE_FUNCTION

namespace hairvk::vk {

namespace {

// Guards the pointers while they are written. Later reads need no lock: a
// caller reads them only after its own call to a load function returned.
std::mutex loadMutex;

// The library stays open for the life of the process: Vulkan objects and the
// validation layer's callbacks may outlive any one Context.
void* openLoaderLibrary() {
  const char* override = std::getenv("HAIRVK_VULKAN_LOADER");
  const bool overridden = override && *override;
  const std::string name = overridden ? override : "libvulkan.so.1";
  void* library = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (library) return library;
  std::string reason = dlerror();
  if (!reason.starts_with(name)) reason = name + ": " + reason;  // glibc's already names it
  // libvulkan.so, the development symlink, serves installs without the versioned name.
  if (!overridden && (library = dlopen("libvulkan.so", RTLD_NOW | RTLD_LOCAL))) return library;
  throw VulkanError("cannot load the Vulkan loader (" + reason +
                    "); install the Debian package libvulkan1 (and a driver such as "
                    "mesa-vulkan-drivers)");
}

template <class Function>
Function required(VkInstance instance, const char* name) {
  auto function = reinterpret_cast<Function>(vkGetInstanceProcAddr(instance, name));
  if (!function) {
    throw VulkanError(std::string("the Vulkan loader has no ") + name +
                      "; hairvk needs a Vulkan 1.1 loader (Debian: libvulkan1)");
  }
  return function;
}

// Set once all of their level are loaded: a load that throws part way is
// tried again in full by the next call.
bool globalFunctionsLoaded = false;
bool instanceFunctionsLoaded = false;

}  // namespace

void loadGlobalFunctions() {
  const std::lock_guard lock(loadMutex);
  if (globalFunctionsLoaded) return;
  void* library = openLoaderLibrary();
  vkGetInstanceProcAddr =
      reinterpret_cast<PFN_vkGetInstanceProcAddr>(dlsym(library, "vkGetInstanceProcAddr"));
  if (!vkGetInstanceProcAddr) {
    throw VulkanError("the Vulkan loader has no vkGetInstanceProcAddr (" +
                      std::string(dlerror()) + ")");
  }
#define HAIRVK_VK_LOAD_FUNCTION(name) name = required<PFN_##name>(VK_NULL_HANDLE, #name);
  HAIRVK_VK_GLOBAL_FUNCTIONS(HAIRVK_VK_LOAD_FUNCTION)
#undef HAIRVK_VK_LOAD_FUNCTION
  vkEnumerateInstanceVersion = reinterpret_cast<PFN_vkEnumerateInstanceVersion>(
      vkGetInstanceProcAddr(VK_NULL_HANDLE, "vkEnumerateInstanceVersion"));
  globalFunctionsLoaded = true;
}

// Loaded once, for every instance and device: for core functions the
// loader's vkGetInstanceProcAddr returns its exported trampolines (the very
// functions linking libvulkan used to bind), which dispatch on the handle
// passed to them, whatever instance or device that is and whichever layers
// it enabled. So several Contexts share one set of pointers, and device
// functions are not queried with vkGetDeviceProcAddr, whose pointers would
// serve only the one device.
void loadInstanceFunctions(VkInstance instance) {
  const std::lock_guard lock(loadMutex);
  if (instanceFunctionsLoaded) return;
#define HAIRVK_VK_LOAD_FUNCTION(name) name = required<PFN_##name>(instance, #name);
  HAIRVK_VK_INSTANCE_FUNCTIONS(HAIRVK_VK_LOAD_FUNCTION)
  HAIRVK_VK_DEVICE_FUNCTIONS(HAIRVK_VK_LOAD_FUNCTION)
#undef HAIRVK_VK_LOAD_FUNCTION
  vkGetBufferDeviceAddress = reinterpret_cast<PFN_vkGetBufferDeviceAddress>(
      vkGetInstanceProcAddr(instance, "vkGetBufferDeviceAddress"));
  instanceFunctionsLoaded = true;
}

}  // namespace hairvk::vk
