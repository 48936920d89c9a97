// `stridemap continue` (being written).
#include "cli_common.hpp"
