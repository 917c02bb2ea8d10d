#include "roughlabel/core/status.h"
// Status is header-only; this file gives the core library a translation unit.
