#include "core/net/internal.h"
