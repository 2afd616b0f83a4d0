#pragma once
// Time series that observers record, shared with the writers (HDF5, summary):
// scalar series by name, and one space-time grid per name (rows over time).
#include <map>
#include <string>
#include <vector>

namespace hf {

struct Series {
  std::vector<double> t;     // simulated time [s]
  std::vector<double> value; // in the unit the name states
};

struct Grid {
  std::vector<double> x;                 // the fixed axis (bin centres) [m]
  std::vector<double> t;                 // one row per time [s]
  std::vector<std::vector<double>> rows; // rows[k][i] at t[k], x[i]
};

class SeriesStore {
public:
  void append(const std::string& name, double t, double v) {
    auto& s = m_series[name];
    s.t.push_back(t);
    s.value.push_back(v);
  }
  void append_row(const std::string& name, const std::vector<double>& x, double t,
                  std::vector<double> row) {
    auto& g = m_grids[name];
    if (g.x.empty()) g.x = x;
    g.t.push_back(t);
    g.rows.push_back(std::move(row));
  }
  const std::map<std::string, Series>& series() const { return m_series; }
  const std::map<std::string, Grid>& grids() const { return m_grids; }

private:
  std::map<std::string, Series> m_series;
  std::map<std::string, Grid> m_grids;
};

} // namespace hf
