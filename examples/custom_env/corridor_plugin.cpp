// The corridor as a plugin: the installed `lnt` runs it with
// `lnt --plugin libcorridor_plugin.so ...` (or LNT_PLUGINS=...), every command
// included, without a program of the user's. Built against lnt::plugin: no
// copy of lnt inside, its calls go to the lnt that loads it.
#include "corridor.hpp"

LNT_PLUGIN { corridor::register_corridor(); }
