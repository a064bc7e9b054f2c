// libFuzzer target: the model JSON reader (sysid/model.h). A model that
// loads must be finite, have the shapes its l, n, m, q say, and survive a
// save/load round trip byte for byte.
#include "cvarl/sysid/model.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using cvarl::fuzz::check;
  const std::string source = "fuzz_model.json";
  return cvarl::fuzz::run(source, [&] {
    const cvarl::sysid::Model m = cvarl::sysid::parse_model(cvarl::fuzz::text(data, size), source);
    check(m.A.rows() == m.n && m.A.cols() == m.n, "A is n x n");
    check(m.B.rows() == m.n && m.B.cols() == m.m, "B is n x m");
    check(m.C.rows() == m.q && m.C.cols() == m.n, "C is q x n");
    check(m.D.rows() == m.q && m.D.cols() == m.m, "D is q x m");
    check(m.K.rows() == m.n && m.K.cols() == m.q, "K is n x q");
    check(m.state_map.rows() == m.n && m.state_map.cols() == m.l * (m.m + m.q),
          "state_map is n x l(m+q)");
    check(m.u_mean.size() == m.m && m.y_mean.size() == m.q, "means have m and q entries");
    check(m.A.allFinite() && m.B.allFinite() && m.C.allFinite() && m.D.allFinite() &&
              m.K.allFinite() && m.R.allFinite() && m.state_map.allFinite(),
          "matrices are finite");
    check(static_cast<int>(m.input_names.size()) == m.m &&
              static_cast<int>(m.output_names.size()) == m.q,
          "one name per channel");
    const std::string once = cvarl::sysid::model_to_json(m).dump(1);
    const std::string twice =
        cvarl::sysid::model_to_json(cvarl::sysid::parse_model(once, source)).dump(1);
    check(once == twice, "save -> load -> save reproduces the file");
  });
}
