#pragma once
// Time series that observers record, shared with the writers (HDF5, summary):
// scalar series by name, and one space-time grid per name (rows over time).
#include "core/BinaryIO.hpp"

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
  void write(std::ostream& out) const {
    write_pod(out, static_cast<std::uint64_t>(m_series.size()));
    for (const auto& [name, s] : m_series) {
      write_string(out, name);
      write_vector(out, s.t);
      write_vector(out, s.value);
    }
    write_pod(out, static_cast<std::uint64_t>(m_grids.size()));
    for (const auto& [name, g] : m_grids) {
      write_string(out, name);
      write_vector(out, g.x);
      write_vector(out, g.t);
      for (const auto& r : g.rows)
        write_vector(out, r);
    }
  }
  void read(std::istream& in) {
    m_series.clear();
    m_grids.clear();
    std::uint64_t n = 0;
    read_pod(in, n);
    for (std::uint64_t k = 0; k < n; ++k) {
      std::string name;
      read_string(in, name);
      Series& s = m_series[name];
      read_vector(in, s.t);
      read_vector(in, s.value);
    }
    read_pod(in, n);
    for (std::uint64_t k = 0; k < n; ++k) {
      std::string name;
      read_string(in, name);
      Grid& g = m_grids[name];
      read_vector(in, g.x);
      read_vector(in, g.t);
      g.rows.resize(g.t.size());
      for (auto& r : g.rows)
        read_vector(in, r);
    }
  }
  const std::map<std::string, Grid>& grids() const { return m_grids; }

private:
  std::map<std::string, Series> m_series;
  std::map<std::string, Grid> m_grids;
};

} // namespace hf
