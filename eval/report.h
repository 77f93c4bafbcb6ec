// The evaluation report: report/index.html (self-contained: images inlined),
// report/report.md (images beside it), PNG plots, qualitative panels, and
// metrics.json (the key figures CI compares).
#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/evaluation.h"

namespace futureloc::eval {

void WriteReport(const EvaluationResult& result, const EvaluationOptions& options, const std::filesystem::path& corpus,
                 const std::filesystem::path& output);

// Compares key metrics with expected values {"name": {"value": v, "tolerance": t}}:
// one line per metric that moved beyond its tolerance or is missing, naming
// the metric, the expected value and the value seen. Empty when all hold.
std::vector<std::string> CompareMetrics(const nlohmann::json& expected, const nlohmann::json& actual);

// Expected values from a run: every key metric with `tolerance`.
nlohmann::json ExpectedFromMetrics(const nlohmann::json& actual, double tolerance);

}  // namespace futureloc::eval
