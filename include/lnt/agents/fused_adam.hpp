// Adam's step over all parameters of a torch::optim::Adam in one pass per
// parameter tensor over raw memory, where LibTorch's own step runs about ten
// tensor operations per parameter. LibTorch's formula (without weight decay or
// amsgrad, which lnt does not use); the moments live in the optimiser's own
// state, so checkpoints stay those of torch::optim::Adam.
#pragma once

#include <torch/torch.h>

#include "lnt/core/work_share.hpp"

namespace lnt {

// One Adam step over the parameters that have a gradient; with `work`, its elements cut into
// pieces that another thread may share (the same numbers either way). Not from within a range
// of the same work share.
void fused_adam_step(torch::optim::Adam& optimizer, WorkShare* work = nullptr);
// Every defined gradient of the optimiser's parameters set to zero in place.
void zero_gradients(torch::optim::Optimizer& optimizer);

}  // namespace lnt
