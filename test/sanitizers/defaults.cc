// The sanitizers' defaults, linked into every executable of a sanitizer
// build (UNVEIL_SANITIZE: CMakePresets.json's asan and tsan), so that every
// run of a program or a test, and gtest's test discovery at build time, has
// them without an environment of its own (an environment variable still
// adds to them). Only reports from inside Debian libraries that are not
// instrumented are suppressed, each with its reason.

extern "C" {

// Any finding ends the program with an error (a test fails, not prints).
const char* __asan_default_options() { return "abort_on_error=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1"; }
const char* __ubsan_default_options() { return "print_stacktrace=1:halt_on_error=1"; }
const char* __tsan_default_options() { return "halt_on_error=1:second_deadlock_stack=1"; }

// - libOpenNI2 (loaded with PCL's io library) unlocks, in its static
//   initialisers, mutexes TSan did not see locked: its own code, before main.
// - OpenCV runs its own parallel loops (the segmentation's morphology) on
//   TBB's worker threads, whose synchronisation TSan cannot see in
//   uninstrumented code: memory allocated on a worker and freed by the caller
//   after the loop is reported as a race. Both libraries' frames are
//   suppressed; unveil passes no code of its own to them.
// - GDAL (loaded by OpenCV's image codecs) takes its own two mutexes in both
//   orders while OpenCV writes a PNG: a lock order inside GDAL.
const char* __tsan_default_suppressions() {
  return "called_from_lib:libOpenNI2.so.0\n"
         "race:libopencv_*\n"
         "race:libtbb.so*\n"
         "deadlock:libgdal.so*\n";
}

}  // extern "C"
