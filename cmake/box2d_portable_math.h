// Included before every Box2D source (cmake/box2d_source.cmake): Box2D's
// sinf, cosf and atan2f become Ooze's portable ones
// (include/ooze/portable_math.hpp). The C and C++ math headers come first, so
// that their own declarations keep the real names.
#pragma once

#include <math.h>
#include <cmath>

#include "ooze/portable_math.hpp"

#define sinf ooze_box2d_sinf
#define cosf ooze_box2d_cosf
#define atan2f ooze_box2d_atan2f
