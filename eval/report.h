// The forms of an evaluation: report.json (every figure, machine-readable),
// report.md (for people), and the table qmocap-eval prints.
#ifndef QMOCAP_EVAL_REPORT_H_
#define QMOCAP_EVAL_REPORT_H_

#include <nlohmann/json.hpp>
#include <string>

#include "eval/evaluate.h"

namespace qmocap::eval {

// report.json; NaN values are null. See docs/metrics.md for the layout.
nlohmann::json ReportJson(const Evaluation& evaluation);
std::string ReportMarkdown(const Evaluation& evaluation);
// The per-DOF table, the summary figures and every failing threshold.
std::string ReportTable(const Evaluation& evaluation);

// A number for JSON: null when NaN or infinite.
nlohmann::json JsonNumber(double value);

}  // namespace qmocap::eval

#endif  // QMOCAP_EVAL_REPORT_H_
