#pragma once
// The loader's stamp of a validated scene (finish.cpp): only the loader sets it.
#include "wirewave/scene.h"

namespace wirewave {

/// Record the fingerprint of every key's value (is_finished() compares against it).
void stamp_finished(SceneDesc& scene);

}  // namespace wirewave
