#pragma once
/// @file
/// Umbrella header of reflexplan's on-line trajectory generation library.
#include "reflexplan/otg/calculator.hpp"
#include "reflexplan/otg/generator.hpp"
#include "reflexplan/otg/input.hpp"
#include "reflexplan/otg/profile.hpp"
#include "reflexplan/otg/result.hpp"
#include "reflexplan/otg/trajectory.hpp"
