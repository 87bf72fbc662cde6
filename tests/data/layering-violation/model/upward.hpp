#pragma once
// A model header that reaches up into run: check-layers must refuse it
// (CTest: engine.layering_check_refuses_an_upward_include).
#include "model/chain.hpp"
#include "run/sweep.hpp"
