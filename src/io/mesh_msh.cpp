#include "io/mesh_io.hpp"
