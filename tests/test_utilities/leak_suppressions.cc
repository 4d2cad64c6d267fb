// Linked into every test executable of a sanitizer build (LOOKAHEAD_SANITIZE): LeakSanitizer
// reads these suppressions at exit. GiNaC and its number library CLN allocate static tables
// that live until the process ends and are never freed; they are not the project's leaks.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libcln.so\nleak:libginac.so\n";
}
