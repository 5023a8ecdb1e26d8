// Placeholder until the implementation lands; keeps the library linkable.
#include "model_io.hpp"
