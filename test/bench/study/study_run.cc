// Stand-in for `adtbench study ambiguity` until apps/adtbench.cc wires CommandStudy.
#include "bench/study/study.h"
#include <cstring>
int main(int argc, char** argv) {
  adt::bench::StudyArgs a;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--quick")) a.quick = true;
    else if (!std::strcmp(argv[i], "--out")) a.out_dir = argv[++i];
  }
  return adt::bench::CommandStudy(a, nullptr);
}
