// evaluate_pair_batch() for any x86-64 CPU (SSE2).
#define MELTDEM_BATCH_NAMESPACE generic
#include "contact_batch.templates.h"
