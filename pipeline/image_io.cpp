// Placeholder until the implementation lands; keeps the library linkable.
#include "image_io.hpp"
