#pragma once
// The units a joint limit is shown and typed in. The study holds SI values (rad, rad/s, N m);
// the editor shows angles in rad or deg and joint speeds in rad/s, rpm or deg/s, as the user
// chooses, and reads a typed value in the shown unit unless the text names its own
// ("38.2 rpm", "90°", "1.5 N·m").

#include <QString>

namespace gs::ui {

enum class LimitQuantity { Angle, Rate, Torque };
enum class AngleUnit { Radian, Degree };
enum class RateUnit { RadianPerSecond, Rpm, DegreePerSecond };

struct LimitUnits {
  AngleUnit angle = AngleUnit::Radian;
  RateUnit rate = RateUnit::RadianPerSecond;
};

/// The shown unit's symbol: "rad", "deg", "rad/s", "rpm", "deg/s" or "N·m".
QString unitSymbol(LimitQuantity quantity, LimitUnits units);
/// An SI value (rad, rad/s, N m) in the shown unit.
double toShownUnit(double si, LimitQuantity quantity, LimitUnits units);
/// A value in the shown unit, in SI.
double fromShownUnit(double shown, LimitQuantity quantity, LimitUnits units);
/// The text a cell shows for an SI value: rad, rad/s and N m to 12 significant digits (what
/// was typed comes back), a converted unit to 6.
QString formatLimit(double si, LimitQuantity quantity, LimitUnits units);

/// Reads a typed limit: a number (C locale: "0.58", "1e-3"; a "−" sign and a decimal comma,
/// "1,5", are accepted; "1,000" is refused as ambiguous) in the shown unit, or followed by a unit of the quantity: rad, deg, ° (angles);
/// rad/s, rpm, deg/s, °/s (speeds); N m, Nm, N·m (torques). Stores the value in SI in `si`.
/// False, with `why` in words ("'abc' is not a number", "rpm is not a unit of an angle (rad,
/// deg)"), for anything else, and for a value that is not finite.
bool parseLimit(const QString& text, LimitQuantity quantity, LimitUnits units, double& si,
                QString& why);
/// Whether a typed limit names its own unit ("30 rpm", "90°"), so that it does not depend on
/// the unit shown.
bool namesUnit(const QString& text);

}  // namespace gs::ui
