#pragma once
// A model header that reaches up into run: check-layers must refuse it
// (CTest: engine.layering_check_refuses_an_upward_include), past a comment with an unmatched
// bracket, values in [0, 1), that once hid every later line from the check.
#include "model/chain.hpp"
#include "run/sweep.hpp"
