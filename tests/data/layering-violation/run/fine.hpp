#pragma once
#include "model/upward.hpp"
