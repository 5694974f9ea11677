#pragma once
// Private to src/env/head: the checks of ObjectSpec and SceneLook under a field prefix of the
// caller's, so that the same object reads "ObjectSpec.rgb[0]" alone and "HeadWorldConfig.object.rgb[0]"
// inside a HeadWorldConfig.

#include <string>

#include "anv1/env/head_scene.hpp"

namespace anv1::head_detail {

/// Throws ConfigError("<prefix>.<field> must be ...") for the first invalid field of `o`.
void check_object(const ObjectSpec& o, const std::string& prefix);

/// Throws ConfigError("<prefix>.<field> must be ...") for the first invalid field of `s`.
void check_look(const SceneLook& s, const std::string& prefix);

}  // namespace anv1::head_detail
