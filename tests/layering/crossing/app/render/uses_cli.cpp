// A deliberate crossing: the renderer including a front end's header by its bare name.
#include "cli_common.h"
