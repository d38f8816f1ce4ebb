// A deliberate violation: viz may not include a system.
#include "motion/clip.h"
#include "crowd/scene.h"
