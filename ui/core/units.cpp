#include "ui/core/units.hpp"

#include <QLocale>
#include <QObject>
#include <QRegularExpression>

#include <cmath>
#include <numbers>

namespace gs::ui {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kRpm = 2.0 * std::numbers::pi / 60.0;

/// The SI value of one shown unit.
double scale(LimitQuantity q, LimitUnits u) {
  switch (q) {
    case LimitQuantity::Angle: return u.angle == AngleUnit::Degree ? kDeg : 1.0;
    case LimitQuantity::Rate:
      return u.rate == RateUnit::Rpm ? kRpm : u.rate == RateUnit::DegreePerSecond ? kDeg : 1.0;
    case LimitQuantity::Torque: return 1.0;
  }
  return 1.0;
}

bool isSi(LimitQuantity q, LimitUnits u) {
  return scale(q, u) == 1.0;
}

QString units(LimitQuantity q) {
  switch (q) {
    case LimitQuantity::Angle: return QObject::tr("an angle (rad, deg)");
    case LimitQuantity::Rate: return QObject::tr("a joint speed (rad/s, rpm, deg/s)");
    case LimitQuantity::Torque: return QObject::tr("a torque (N m)");
  }
  return {};
}

}  // namespace

QString unitSymbol(LimitQuantity q, LimitUnits u) {
  switch (q) {
    case LimitQuantity::Angle: return u.angle == AngleUnit::Degree ? "deg" : "rad";
    case LimitQuantity::Rate:
      return u.rate == RateUnit::Rpm               ? "rpm"
             : u.rate == RateUnit::DegreePerSecond ? "deg/s"
                                                   : "rad/s";
    case LimitQuantity::Torque: return QStringLiteral("N·m");
  }
  return {};
}

double toShownUnit(double si, LimitQuantity q, LimitUnits u) {
  return si / scale(q, u);
}

double fromShownUnit(double shown, LimitQuantity q, LimitUnits u) {
  return shown * scale(q, u);
}

QString formatLimit(double si, LimitQuantity q, LimitUnits u) {
  return QLocale::c().toString(toShownUnit(si, q, u), 'g', isSi(q, u) ? 12 : 6);
}

bool parseLimit(const QString& text, LimitQuantity q, LimitUnits u, double& si, QString& why) {
  QString t = text.trimmed();
  if (t.isEmpty()) {
    why = QObject::tr("a value is required");
    return false;
  }
  t.replace(QChar(0x2212), '-');  // a typed or pasted minus sign
  static const QRegularExpression split(
      QStringLiteral(R"(^([-+]?(?:\d+[.,]?\d*|[.,]\d+)(?:[eE][-+]?\d+)?)\s*(.*)$)"));
  const auto m = split.match(t);
  if (!m.hasMatch()) {
    why = QObject::tr("'%1' is not a number").arg(text.trimmed());
    return false;
  }
  QString number = m.captured(1);
  // A comma is a decimal mark ("1,5"), but before exactly three digits it may as well be a
  // thousands separator ("1,000"): refused rather than guessed.
  static const QRegularExpression thousands(QStringLiteral(R"(,\d{3}(?:[eE]|$))"));
  if (number.contains(thousands)) {
    why = QObject::tr("'%1' is ambiguous: write 1000 or 1.000 (no thousands separator)")
              .arg(text.trimmed());
    return false;
  }
  number.replace(',', '.');
  bool ok = false;
  const double v = QLocale::c().toDouble(number, &ok);
  if (!ok || !std::isfinite(v)) {
    why = QObject::tr("'%1' is not a finite number").arg(text.trimmed());
    return false;
  }
  const QString unit = m.captured(2).trimmed().toLower().remove(' ');
  double factor = 0.0;
  if (unit.isEmpty()) {
    factor = scale(q, u);
  } else {
    struct Known {
      const char* name;
      LimitQuantity quantity;
      double factor;
    };
    static const Known kKnown[] = {
        {"rad", LimitQuantity::Angle, 1.0},  {"deg", LimitQuantity::Angle, kDeg},
        {"°", LimitQuantity::Angle, kDeg},   {"rad/s", LimitQuantity::Rate, 1.0},
        {"rpm", LimitQuantity::Rate, kRpm},  {"deg/s", LimitQuantity::Rate, kDeg},
        {"°/s", LimitQuantity::Rate, kDeg},  {"nm", LimitQuantity::Torque, 1.0},
        {"n·m", LimitQuantity::Torque, 1.0}, {"n*m", LimitQuantity::Torque, 1.0},
    };
    const Known* found = nullptr;
    for (const Known& k : kKnown) {
      if (unit == QString::fromUtf8(k.name)) found = &k;
    }
    if (!found) {
      why = QObject::tr("'%1' is not a unit GaitStudio knows; %2 is %3")
                .arg(m.captured(2).trimmed(), QObject::tr("this limit"), units(q));
      return false;
    }
    if (found->quantity != q) {
      why = QObject::tr("%1 is not a unit of %2").arg(m.captured(2).trimmed(), units(q));
      return false;
    }
    factor = found->factor;
  }
  si = v * factor;
  return true;
}

bool namesUnit(const QString& text) {
  static const QRegularExpression unit(QStringLiteral(R"([0-9.,]\s*[^\s0-9.,eE+\-−])"));
  return text.trimmed().contains(unit);
}

}  // namespace gs::ui
