// A deliberate violation for the layering check: perf may not include crowd.
#include "crowd/scene.h"
