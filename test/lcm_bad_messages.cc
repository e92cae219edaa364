// lcm_bad_messages URL: publishes the fault tests' bad messages
// (test/bad_messages.h) once on URL, for the two-process test.
#include <cstdio>

#include "test/bad_messages.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: lcm_bad_messages URL\n");
    return 2;
  }
  lcm::LCM bus(argv[1]);
  if (!bus.good()) {
    std::fprintf(stderr, "lcm_bad_messages: cannot open %s\n", argv[1]);
    return 1;
  }
  unveil::Joints q;
  q << 0.0, -1.57, 1.57, -1.57, -1.57, 0.0;
  unveil::PublishBadMessages(&bus, q);
  return 0;
}
