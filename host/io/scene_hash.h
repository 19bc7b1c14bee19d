// What a render is a render of, as a short string: merge refuses to average
// images whose scenes differ, and a render farm (Slurm) compares the parts
// it collects by it.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "io/scene.h"

namespace hairvk {

// "fnv1a64:" and 16 hex digits: FNV-1a (64 bits) over the scene file's
// bytes, the bytes of every file the scene names (hair and mesh files, the
// environment map, in the scene's order) and the resolution rendered (which
// --res may change). The seed, spp and output are left out, so renders that
// differ only in them match. A check against mistakes, not against forgery.
// `edits`, when not empty, is hashed after them: what a render changed from
// the files (the preview's orbit camera and panel), so its image does not
// match renders of the files as they are. Throws InputError when a file
// cannot be read.
std::string sceneHash(const Scene& scene, std::string_view edits = {});

// The files a render of `scene` reads: the scene file, then the files it
// names, in the order sceneHash reads them. An output must be none of them.
std::vector<std::string> filesReadBy(const Scene& scene);

}  // namespace hairvk
