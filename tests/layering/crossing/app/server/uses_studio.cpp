// Fixture: the server reaching into the Studio through its include root.
#include "blendmetric/studio/studio_app.h"
