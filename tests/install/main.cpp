// Uses the installed libraries: the damage law (shared_material), a CSV round trip (io) and the
// version; tests/install.sh compares the printed lines with their known values.
#include <filesystem>
#include <iostream>

#include "crushband/io/csv.hpp"
#include "crushband/material/damage.hpp"
#include "crushband/version.hpp"

int main() {
  crushband::material::Parameters p;
  p.kappa0 = 1e-4;
  p.a = 0.5;
  p.b = 1e4;
  // Eq. 1 at κ = 2κ0: 1 − ½(½ + ½e⁻¹) = 0.658030.
  const double d = crushband::material::damage(p, 2e-4);
  const std::filesystem::path csv = "consumer.csv";
  {
    crushband::io::CsvWriter out(csv, {"kappa", "d"});
    out.row({2e-4, d});
  }
  std::cout.precision(6);
  std::cout << std::fixed << "damage " << d << "\n"
            << "csv " << crushband::io::read_csv(csv).at("d").at(0) << "\n"
            << "version " << crushband::version() << "\n";
}
