#include "ui/widgets/run_history.hpp"

#include <QHBoxLayout>
#include <QHeaderView>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include <map>

namespace gs::ui {
namespace {

/// Every leaf of a JSON document as "$.a.b" → its text; arrays of numbers (the initial guess)
/// are one leaf.
void flatten(const QJsonValue& v, const QString& key, std::map<QString, QString>& out) {
  if (v.isObject()) {
    const QJsonObject o = v.toObject();
    for (auto it = o.begin(); it != o.end(); ++it) flatten(it.value(), key + "." + it.key(), out);
    return;
  }
  if (v.isArray()) {
    out[key] = QString::fromUtf8(QJsonDocument(v.toArray()).toJson(QJsonDocument::Compact));
    return;
  }
  if (v.isDouble()) {
    // Compared exactly (17 digits), shown with 6 (differences): 0.58 → 0.5800001 is a change.
    out[key] = QString::number(v.toDouble(), 'g', 17);
  } else if (v.isBool()) {
    out[key] = v.toBool() ? QStringLiteral("on") : QStringLiteral("off");
  } else if (v.isString()) {
    out[key] = v.toString();
  } else {
    out[key] = QStringLiteral("none");
  }
}

std::map<QString, QString> leaves(const std::string& json) {
  std::map<QString, QString> out;
  const QJsonDocument d = QJsonDocument::fromJson(QByteArray::fromStdString(json));
  if (d.isObject()) flatten(d.object(), QStringLiteral("$"), out);
  return out;
}

QTableWidgetItem* cell(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return item;
}

}  // namespace

QString RunHistory::differences(const std::string& before_json, const std::string& after_json,
                                const std::function<QString(const QString&)>& name_of, int limit) {
  const std::map<QString, QString> a = leaves(before_json), b = leaves(after_json);
  QStringList items;
  auto name = [&](const QString& key) { return name_of ? name_of(key) : key; };
  // A number as a person reads it (6 significant digits); anything else as it is.
  auto shown = [](const QString& v) {
    bool number = false;
    const double x = v.toDouble(&number);
    return number ? QString::number(x, 'g', 6) : v;
  };
  for (const auto& [key, value] : b) {
    const auto it = a.find(key);
    if (it == a.end()) {
      items << tr("%1 set to %2").arg(name(key), shown(value));
    } else if (it->second != value) {
      const QString was = shown(it->second), now = shown(value);
      items << (now.size() > 24 || was.size() > 24 ? tr("%1 changed").arg(name(key))
                : was == now                       ? tr("%1 %2 → %3 (in the 7th digit or later)")
                                   .arg(name(key), was, QString::number(value.toDouble(), 'g', 10))
                             : QStringLiteral("%1 %2 → %3").arg(name(key), was, now));
    }
  }
  for (const auto& [key, value] : a) {
    if (!b.count(key)) items << tr("%1 no longer set (was %2)").arg(name(key), shown(value));
  }
  if (items.isEmpty()) return tr("no change");
  if (items.size() > limit) {
    const auto more = items.size() - limit;
    items = items.mid(0, limit);
    items << tr("and %1 more").arg(more);
  }
  return items.join(QStringLiteral("; "));
}

RunHistory::RunHistory(std::function<QString(const QString&)> name_of, QWidget* parent)
    : QWidget(parent), name_of_(std::move(name_of)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  table_ = new QTableWidget(0, 7, this);
  table_->setObjectName("runHistoryTable");
  table_->setHorizontalHeaderLabels({tr("#"), tr("Ended"), tr("Status"), tr("J_Γ"),
                                     tr("Speed (m/s)"), tr("Max |Γ| (N m)"),
                                     tr("What changed since the run before")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setWordWrap(false);
  layout->addWidget(table_, 1);
  auto* buttons = new QHBoxLayout;
  show_ = new QPushButton(tr("Show"), this);
  show_->setToolTip(tr("Show the selected run in the result views (or double-click it)"));
  pin_ = new QPushButton(tr("Pin as reference"), this);
  pin_->setToolTip(
      tr("Overlay the selected run on every chart (dash-dot) and compare the "
         "shown result with it in the summary"));
  unpin_ = new QPushButton(tr("Unpin"), this);
  unpin_->setToolTip(tr("No reference"));
  for (QPushButton* b : {show_, pin_, unpin_}) buttons->addWidget(b);
  buttons->addStretch(1);
  layout->addLayout(buttons);
  connect(show_, &QPushButton::clicked, this, [this] {
    if (selectedIndex() >= 0) Q_EMIT showRequested(selectedIndex());
  });
  connect(table_, &QTableWidget::cellDoubleClicked, this,
          [this](int row, int) { Q_EMIT showRequested(row); });
  connect(pin_, &QPushButton::clicked, this, [this] { setReference(selectedIndex()); });
  connect(unpin_, &QPushButton::clicked, this, [this] { setReference(-1); });
  connect(table_, &QTableWidget::itemSelectionChanged, this, [this] {
    const int i = selectedIndex();
    show_->setEnabled(i >= 0);
    // A run that evaluated nothing has no gait to compare with.
    pin_->setEnabled(i >= 0 && !records_[static_cast<std::size_t>(i)].outcome.view.empty());
  });
  show_->setEnabled(false);
  pin_->setEnabled(false);
  unpin_->setEnabled(false);
}

const RunRecord& RunHistory::add(const SolveOutcome& outcome) {
  RunRecord r;
  r.number = static_cast<int>(records_.size()) + 1;
  r.finished = QDateTime::currentDateTime();
  r.outcome = outcome;
  r.changes = records_.empty()
                  ? tr("first run")
                  : differences(records_.back().outcome.basis_json, outcome.basis_json, name_of_);
  records_.push_back(std::move(r));
  addRow(records_.back());
  // At most kMaxRecords runs (each holds its prepared study and solve): the oldest one that
  // is not the reference goes.
  if (records_.size() > kMaxRecords) {
    const int drop = reference_ == 0 ? 1 : 0;
    records_.erase(records_.begin() + drop);
    table_->removeRow(drop);
    if (reference_ > drop) --reference_;
  }
  return records_.back();
}

void RunHistory::addRow(const RunRecord& r) {
  const int row = table_->rowCount();
  table_->insertRow(row);
  const GaitViewData& v = r.outcome.view;
  double max_torque = 0.0;
  for (const Vector12d& t : v.torque_Nm) max_torque = std::max(max_torque, t.cwiseAbs().maxCoeff());
  table_->setItem(row, 0, cell(QString::number(r.number)));
  table_->setItem(row, 1, cell(r.finished.toString(QStringLiteral("HH:mm:ss"))));
  table_->setItem(row, 2, cell(QString::fromStdString(v.status)));
  table_->setItem(row, 3, cell(QString::number(v.cost_J, 'g', 6)));
  table_->setItem(row, 4, cell(QString::number(v.speed_mps, 'f', 4)));
  table_->setItem(row, 5, cell(QString::number(max_torque, 'f', 3)));
  QTableWidgetItem* changes = cell(r.changes);
  changes->setToolTip(r.outcome.source + "\n" + r.changes);
  table_->setItem(row, 6, changes);
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->scrollToBottom();
}

int RunHistory::selectedIndex() const {
  const QList<QTableWidgetItem*> s = table_->selectedItems();
  return s.isEmpty() ? -1 : s.first()->row();
}

void RunHistory::setReference(int index) {
  if (index >= static_cast<int>(records_.size()) ||
      (index >= 0 && records_[static_cast<std::size_t>(index)].outcome.view.empty()))
    index = -1;
  if (index == reference_) return;
  reference_ = index;
  markReference();
  unpin_->setEnabled(reference_ >= 0);
  Q_EMIT referenceChanged(reference_);
}

void RunHistory::markReference() {
  for (int row = 0; row < table_->rowCount(); ++row) {
    QTableWidgetItem* number = table_->item(row, 0);
    const bool ref = row == reference_;
    number->setText(ref ? tr("%1 (ref)").arg(records_[static_cast<std::size_t>(row)].number)
                        : QString::number(records_[static_cast<std::size_t>(row)].number));
    for (int c = 0; c < table_->columnCount(); ++c) {
      QFont f = table_->item(row, c)->font();
      f.setBold(ref);
      table_->item(row, c)->setFont(f);
    }
  }
  // Bold text is wider: fit the columns again, or the pinned row's figures end in "…".
  table_->resizeColumnsToContents();
  table_->horizontalHeader()->setStretchLastSection(true);
}

}  // namespace gs::ui
