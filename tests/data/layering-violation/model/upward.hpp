#pragma once
// A model header that reaches up into run: check-layers must refuse it (engine.layering_check_refuses).
#include "model/chain.hpp"
#include "run/sweep.hpp"
