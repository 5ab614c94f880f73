// Forward declarations of MuJoCo's model and data, for headers that only pass
// pointers to them (the full definitions are in <mujoco/mujoco.h>).
#pragma once

struct mjModel_;
struct mjData_;
typedef struct mjModel_ mjModel;
typedef struct mjData_ mjData;
