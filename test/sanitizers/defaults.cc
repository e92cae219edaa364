// The sanitizers' defaults, linked into every executable of a sanitizer
// build (UNVEIL_SANITIZE: CMakePresets.json's asan and tsan), so that every
// run of a program or a test, and gtest's test discovery at build time, has
// them without an environment of its own (an environment variable still
// adds to them). Only reports from inside Debian libraries that are not
// instrumented are suppressed, each with its reason.

extern "C" {

// Any finding ends the program with an error (a test fails, not prints).
const char* __asan_default_options() { return "abort_on_error=1:detect_stack_use_after_return=1:strict_init_order=1"; }
const char* __ubsan_default_options() { return "print_stacktrace=1:halt_on_error=1"; }
const char* __tsan_default_options() { return "halt_on_error=1:second_deadlock_stack=1"; }

// libOpenNI2 (loaded with PCL's io library) unlocks, in its static
// initialisers, mutexes TSan did not see locked: its own code, before main.
const char* __tsan_default_suppressions() { return "called_from_lib:libOpenNI2.so.0\n"; }

}  // extern "C"
