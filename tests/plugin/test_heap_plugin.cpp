// Same alignments as mrqp::core, but Eigen's heap blocks from plain malloc (the core uses
// Eigen's handmade allocator): a vector one side allocates, the other cannot free.
#define EIGEN_MALLOC_ALREADY_ALIGNED 1
#include "mrqp/plugin/plugin.hpp"

MRQP_PLUGIN("test_heap") {}
