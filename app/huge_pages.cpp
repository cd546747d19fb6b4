#include "huge_pages.hpp"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

namespace paraquad::cli {

void restart_with_huge_pages(char** argv) {
#ifdef __GLIBC__
  const char* opt_out = std::getenv("PARAQUAD_HUGE_PAGES");
  if (opt_out != nullptr && std::string(opt_out) == "0") return;
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  const std::string current = tunables != nullptr ? tunables : "";
  // Set already (by the user, or by the start that came first): never a second exec.
  if (current.find("glibc.malloc.hugetlb") != std::string::npos) return;
  // Valgrind does not follow an exec unless asked: the run would leave it.
  const char* preload = std::getenv("LD_PRELOAD");
  if (preload != nullptr && std::string(preload).find("vgpreload") != std::string::npos) return;
  // Only where huge pages come on request: with "always" the kernel gives them anyway,
  // with "never" not at all.
  std::ifstream mode_file("/sys/kernel/mm/transparent_hugepage/enabled");
  const std::string mode((std::istreambuf_iterator<char>(mode_file)),
                         std::istreambuf_iterator<char>());
  if (mode.find("[madvise]") == std::string::npos) return;
  const std::string value =
      current.empty() ? "glibc.malloc.hugetlb=1" : current + ":glibc.malloc.hugetlb=1";
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv("/proc/self/exe", argv);
  // The exec failed (no /proc): go on without, leaving the environment as it was.
  if (tunables != nullptr)
    setenv("GLIBC_TUNABLES", current.c_str(), 1);
  else
    unsetenv("GLIBC_TUNABLES");
#else
  (void)argv;
#endif
}

bool huge_pages_requested() {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables == nullptr) return false;
  const std::string t = tunables;
  return t.find("glibc.malloc.hugetlb=1") != std::string::npos ||
         t.find("glibc.malloc.hugetlb=2") != std::string::npos;
}

}  // namespace paraquad::cli
