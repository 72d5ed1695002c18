// evaluate_pair_batch() for CPUs with AVX2 and FMA; this file is compiled
// with -mavx2 -mfma (CMakeLists.txt) and only called when the CPU has them.
#define MELTDEM_BATCH_NAMESPACE avx2
#include "contact_batch.templates.h"
