#include "lookahead/sweep/mpi_launch.h"

#include <cstdlib>
#include <exception>
#include <string>

namespace lookahead {

int MpiLaunchedWorldSize() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const char* value = std::getenv(name)) {
      try {
        const int size = std::stoi(value);
        if (size > 0) return size;
      } catch (const std::exception&) {
        // not a number: try the next variable
      }
    }
  }
  return 0;
}

}  // namespace lookahead
