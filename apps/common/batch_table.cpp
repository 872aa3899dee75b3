#include "batch_table.hpp"

#include <algorithm>
#include <iomanip>

#include "haptictwin/io/quote_input.hpp"

namespace haptictwin::app {

TableRow tableRow(const BatchJob& job, const JobResult& r) {
  TableRow row;
  row.name = job.name;
  row.status = r.done ? "done" : r.ok ? "ok" : "FAILED";
  row.steps = r.steps;
  row.simulated_s = r.simulated_s;
  row.wall_s = r.wall_s;
  row.detail = r.ok ? r.limits_hit : r.error;
  return row;
}

void printJobTable(std::ostream& out, const std::vector<TableRow>& rows) {
  int status_width = 8;
  for (const TableRow& r : rows) {
    status_width = std::max(status_width, static_cast<int>(r.status.size()) + 1);
  }
  const std::ios::fmtflags flags = out.flags();
  const std::streamsize precision = out.precision();
  out << std::left << std::setw(24) << "job" << std::setw(status_width) << "status" << std::right
      << std::setw(10) << "steps" << std::setw(10) << "sim s" << std::setw(9) << "wall s"
      << "  limits hit / error\n";
  out << std::fixed;
  for (const TableRow& r : rows) {
    out << std::left << std::setw(24) << shownInput(r.name, 23) << std::setw(status_width)
        << r.status << std::right;
    if (r.steps) {
      out << std::setw(10) << *r.steps << std::setw(10) << std::setprecision(2) << r.simulated_s
          << std::setw(9) << std::setprecision(2) << r.wall_s;
    } else {
      out << std::setw(10) << "-" << std::setw(10) << "-" << std::setw(9) << "-";
    }
    out << "  " << r.detail << "\n";
  }
  out.flags(flags);
  out.precision(precision);
}

void printJobList(std::ostream& out, const std::vector<BatchJob>& jobs,
                  const std::vector<std::size_t>& which) {
  out << "index\tname\toutput\tdefined_at\n";
  for (const std::size_t j : which) {
    // shownInput escapes a tab or another control byte, so no field holds a tab; `where` is
    // made of shown names already (the manifest's path, the job's name).
    out << j << "\t" << shownInput(jobs[j].name, kMaxQuotedPathBytes) << "\t"
        << shownPath(jobs[j].output) << "\t" << jobs[j].where << "\n";
  }
}

}  // namespace haptictwin::app
