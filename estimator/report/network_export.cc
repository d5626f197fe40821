#include "estimator/report/network_export.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "io/errors.h"
#include "io/text_format.h"
#include "models/angle.h"

namespace azt {
namespace {

// 1 mgon = 10 cc (centicentigon, 1e-4 gon).
constexpr double kCcPerMgon = 10.0;

// Matrix entries: 12 significant digits.
std::string Entry(double v) { return StrPrintf("%.12g", v); }

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::vector<std::string> SplitCsv(const std::string& line,
                                  const std::string& file, int line_no) {
  std::vector<std::string> out;
  std::string cur;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cur += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cur += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) throw InputError(file, line_no, "unterminated quoted field");
  out.push_back(cur);
  return out;
}

double ParseNumber(const std::string& s, const std::string& file, int line_no,
                   const std::string& what) {
  std::size_t used = 0;
  double v = 0.0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != s.size() || !std::isfinite(v)) {
    throw InputError(file, line_no,
                     what + ": a finite number expected, got '" + s + "'");
  }
  return v;
}

std::string XmlEscape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&apos;";
        break;
      default:
        o += c;
    }
  }
  return o;
}

const char* KindName(ExportParameter::Kind k) {
  return k == ExportParameter::Kind::kStation ? "station" : "transfer";
}

}  // namespace

namespace {

int CovarianceIndex(const batch::BatchResult& r, const std::string& name,
                    const std::string& campaign_name) {
  for (std::size_t i = 0; i < r.covariance.parameters.size(); ++i)
    if (r.covariance.parameters[i] == "o_" + name) return static_cast<int>(i);
  throw InputError(
      campaign_name, 0,
      "station " + name + " is estimated but has no covariance entry");
}

std::string Mgon(double rad) { return StrPrintf("%.4f", RadToMgon(rad)); }

// The header lines on the datum (NetworkExport::header).
std::vector<std::string> DatumHeader(const NetworkExport& e) {
  std::vector<std::string> h;
  if (e.datum.empty()) {
    h.push_back("datum: no known station");
    return h;
  }
  std::string d = "datum (known stations, not exported as results):";
  bool weighted = false;
  for (const DatumStation& s : e.datum) {
    d += " " + s.station + " " +
         StrPrintf("%.9f", RadToGon(s.orientation_rad)) + " gon " +
         (s.sigma_rad > 0.0 ? "sigma " + Mgon(s.sigma_rad) + " mgon"
                            : std::string("fixed"));
    weighted |= s.sigma_rad > 0.0;
  }
  h.push_back(d);
  if (e.datum_sigma_included && weighted) {
    h.push_back(
        "station covariance INCLUDES the datum's sigma and the correlations "
        "it induces: for a network that does not hold the datum (merged "
        "into the network that supplied the datum it would count twice)");
  } else {
    h.push_back(
        "station values and covariance are CONDITIONAL ON THE DATUM (as if "
        "the known stations were exact at their given values): the network "
        "must hold the datum itself" +
        std::string(e.datum_sigma_included
                        ? "; the datum is fixed, so there is no sigma to "
                          "include"
                        : "; azt process --export_datum_sigma includes the "
                          "weighted datum's sigma"));
  }
  return h;
}

}  // namespace

NetworkExport BuildNetworkExport(const batch::BatchResult& r,
                                 const std::string& campaign_name,
                                 const ExportOptions& options) {
  NetworkExport e;
  e.campaign = campaign_name;
  e.variance_factor = r.variance_factor;
  e.datum_sigma_included = options.include_datum_sigma;
  std::vector<int> x_index, d_index;  // into r.covariance
  Eigen::VectorXd d_shift_rad;        // d0 - d^ of the weighted datum
  std::vector<double> shifts;
  for (const batch::StationEstimate& s : r.stations) {
    if (s.known) {
      DatumStation d{s.name, s.orientation_rad, s.estimated ? s.sigma_rad : 0};
      if (options.stations != nullptr) {
        for (const StationSpec& st : *options.stations) {
          if (st.name != s.name || !st.orientation_gon) continue;
          d.orientation_rad = GonToRad(*st.orientation_gon);
          d.sigma_rad = MgonToRad(st.sigma_mgon);
        }
      }
      if (s.estimated) {
        d_index.push_back(CovarianceIndex(r, s.name, campaign_name));
        shifts.push_back(
            WrapRadSymmetric(d.orientation_rad - s.orientation_rad));
      }
      e.datum.push_back(d);
      continue;
    }
    if (!s.estimated) continue;
    ExportParameter p;
    p.kind = ExportParameter::Kind::kStation;
    p.name = "o_" + s.name;
    p.station = s.name;
    p.value_rad = s.orientation_rad;
    e.parameters.push_back(p);
    x_index.push_back(CovarianceIndex(r, s.name, campaign_name));
  }
  const std::size_t ns = e.parameters.size(), nd = d_index.size();
  const Eigen::MatrixXd& S = r.covariance.matrix;
  Eigen::MatrixXd Sxx(ns, ns), Sxd(ns, nd), Sdd(nd, nd);
  for (std::size_t a = 0; a < ns; ++a) {
    for (std::size_t b = 0; b < ns; ++b) Sxx(a, b) = S(x_index[a], x_index[b]);
    for (std::size_t b = 0; b < nd; ++b) Sxd(a, b) = S(x_index[a], d_index[b]);
  }
  for (std::size_t a = 0; a < nd; ++a)
    for (std::size_t b = 0; b < nd; ++b) Sdd(a, b) = S(d_index[a], d_index[b]);
  Eigen::VectorXd x_shift = Eigen::VectorXd::Zero(ns);
  if (nd > 0 && !options.include_datum_sigma) {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(Sdd);
    d_shift_rad = Eigen::Map<const Eigen::VectorXd>(shifts.data(), nd);
    x_shift = Sxd * ldlt.solve(d_shift_rad);
    Sxx -= Sxd * ldlt.solve(Sxd.transpose());
  }
  for (std::size_t a = 0; a < ns; ++a) {
    ExportParameter& p = e.parameters[a];
    p.value_rad = WrapRad0To2Pi(p.value_rad + x_shift(a));
    p.sigma_rad = std::sqrt(std::max(0.0, Sxx(a, a)));
  }
  for (const batch::TransferEstimate& t : r.transfers) {
    ExportParameter p;
    p.kind = ExportParameter::Kind::kTransfer;
    p.name = t.set + ":" + t.from + "->" + t.to;
    p.set = t.set;
    p.from = t.from;
    p.to = t.to;
    p.value_rad = WrapRadSymmetric(t.orientation_offset_rad);
    p.sigma_rad = t.sigma_rad;
    e.parameters.push_back(p);
  }
  const std::size_t n = e.parameters.size();
  const std::size_t nt = n - ns;
  if (static_cast<std::size_t>(r.transfer_covariance.matrix.rows()) != nt) {
    throw InputError(campaign_name, 0,
                     "the transfer covariance does not match the transfers");
  }
  e.covariance_rad2 = Eigen::MatrixXd::Zero(n, n);
  e.covariance_rad2.topLeftCorner(ns, ns) = Sxx;
  if (nt > 0)
    e.covariance_rad2.block(ns, ns, nt, nt) = r.transfer_covariance.matrix;
  e.header = DatumHeader(e);
  if (!r.variance_components.empty()) {
    e.sigma = "estimated components";
    e.sigma_line = "sigmas from estimated variance components (a-priori "
                   "variances times the factor of their group:";
    for (const batch::VarianceComponent& vc : r.variance_components) {
      e.sigma_line += " " + (vc.group == "ac" ? "AC " + vc.station
                                              : std::string("IMU")) +
                      " " +
                      (vc.estimated ? StrPrintf("%.3f", vc.factor) + " +- " +
                                          StrPrintf("%.3f", vc.sigma)
                                    : std::string("1 (not estimated)"));
    }
    e.sigma_line += ")";
  }
  e.header.push_back(e.sigma_line);
  if (!options.frame.empty()) {
    e.header.insert(e.header.begin(), "frame of every value: " + options.frame);
  }
  return e;
}

AzimuthExport BuildAzimuthExport(const NetworkExport& ex,
                                 const std::vector<StationSpec>& stations) {
  AzimuthExport out;
  out.header = ex.header;
  std::vector<int> rows;
  for (const StationSpec& st : stations) {
    int idx = -1;
    for (std::size_t i = 0; i < ex.parameters.size(); ++i) {
      const ExportParameter& p = ex.parameters[i];
      if (p.kind == ExportParameter::Kind::kStation && p.station == st.name)
        idx = static_cast<int>(i);
    }
    if (idx < 0) {
      if (st.reference) {
        out.notes.push_back(
            "station " + st.name + ": reference " + st.reference->target +
            " not exported, the orientation is " +
            (st.orientation_gon
                 ? std::string(st.sigma_mgon > 0.0 ? "weighted" : "fixed") +
                       " datum (the network's input, not an azt result)"
                 : std::string("not estimated")));
      }
      continue;
    }
    if (!st.reference) {
      out.notes.push_back("station " + st.name +
                          ": no 'reference' in the campaign, so no azimuth "
                          "(its orientation is in covariance.csv/.json)");
      continue;
    }
    AzimuthObservation a;
    a.from = st.name;
    a.to = st.reference->target;
    a.hz_rad = GonToRad(st.reference->hz_gon);
    a.hz_sigma_rad = MgonToRad(st.reference->sigma_mgon);
    a.azimuth_rad = WrapRad0To2Pi(ex.parameters[idx].value_rad + a.hz_rad);
    a.yaml_line = st.yaml_line;
    out.azimuths.push_back(a);
    rows.push_back(idx);
  }
  const std::size_t n = rows.size();
  out.covariance_rad2.resize(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j)
      out.covariance_rad2(i, j) = ex.covariance_rad2(rows[i], rows[j]);
    out.covariance_rad2(i, i) +=
        out.azimuths[i].hz_sigma_rad * out.azimuths[i].hz_sigma_rad;
    out.azimuths[i].sigma_rad =
        std::sqrt(std::max(0.0, out.covariance_rad2(i, i)));
  }
  return out;
}

std::string CovarianceCsv(const NetworkExport& ex) {
  std::ostringstream o;
  const std::size_t n = ex.parameters.size();
  o << "# azt covariance export for network adjustment, campaign '"
    << ex.campaign << "'\n"
    << "# batch adjustment, a-posteriori variance factor s0^2 = "
    << StrPrintf("%.4f", ex.variance_factor)
    << " (covariance not scaled by it)\n";
  for (const std::string& h : ex.header) o << "# " << h << "\n";
  o << "# kind station: orientation o of the station (joint adjustment of all "
       "sets), azimuth of a line of sight = Hz + o, value in [0, 400) gon\n"
    << "# kind transfer: orientation offset o_to - o_from of one ride (set "
       "alone, its first occupation as datum), value in (-200, 200] gon\n"
    << "# use the stations or the transfers, not both: they come from the "
       "same data; their cross covariances are not computed (0)\n"
    << "# section 1: the parameters; section 2 (after a blank line): the "
       "covariance matrix in mgon^2, rows and columns in the order of "
       "section 1\n";
  o << "index,name,kind,station,set,from,to,value_gon,sigma_mgon\n";
  for (std::size_t i = 0; i < n; ++i) {
    const ExportParameter& p = ex.parameters[i];
    o << i + 1 << "," << CsvField(p.name) << "," << KindName(p.kind) << ","
      << CsvField(p.station) << "," << CsvField(p.set) << ","
      << CsvField(p.from) << "," << CsvField(p.to) << ","
      << StrPrintf("%.9f", RadToGon(p.value_rad)) << ","
      << StrPrintf("%.6f", RadToMgon(p.sigma_rad)) << "\n";
  }
  o << "\ncovariance_mgon2";
  for (const ExportParameter& p : ex.parameters) o << "," << CsvField(p.name);
  o << "\n";
  const double f = RadToMgon(1.0);
  for (std::size_t i = 0; i < n; ++i) {
    o << CsvField(ex.parameters[i].name);
    for (std::size_t j = 0; j < n; ++j)
      o << "," << Entry(ex.covariance_rad2(i, j) * f * f);
    o << "\n";
  }
  return o.str();
}

NetworkExport ParseCovarianceCsv(const std::string& text,
                                 const std::string& file) {
  NetworkExport ex;
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  enum { kParamHeader, kParams, kMatrixHeader, kMatrix } state = kParamHeader;
  std::size_t row = 0;
  std::vector<std::vector<double>> m;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == '#') continue;
    if (line.empty()) {
      if (state == kParams) state = kMatrixHeader;
      continue;
    }
    const std::vector<std::string> f = SplitCsv(line, file, line_no);
    if (state == kParamHeader) {
      if (line != "index,name,kind,station,set,from,to,value_gon,sigma_mgon")
        throw InputError(file, line_no, "the parameter header row expected");
      state = kParams;
    } else if (state == kParams) {
      if (f.size() != 9)
        throw InputError(file, line_no,
                         "9 fields expected, got " + std::to_string(f.size()));
      const double index = ParseNumber(f[0], file, line_no, "index");
      if (index != static_cast<double>(ex.parameters.size() + 1))
        throw InputError(file, line_no,
                         "index " + std::to_string(ex.parameters.size() + 1) +
                             " expected, got " + f[0]);
      ExportParameter p;
      p.name = f[1];
      if (f[2] == "station") {
        p.kind = ExportParameter::Kind::kStation;
      } else if (f[2] == "transfer") {
        p.kind = ExportParameter::Kind::kTransfer;
      } else {
        throw InputError(
            file, line_no,
            "kind 'station' or 'transfer' expected, got '" + f[2] + "'");
      }
      p.station = f[3];
      p.set = f[4];
      p.from = f[5];
      p.to = f[6];
      p.value_rad = GonToRad(ParseNumber(f[7], file, line_no, "value_gon"));
      p.sigma_rad = MgonToRad(ParseNumber(f[8], file, line_no, "sigma_mgon"));
      ex.parameters.push_back(p);
    } else if (state == kMatrixHeader) {
      if (f.empty() || f[0] != "covariance_mgon2" ||
          f.size() != ex.parameters.size() + 1)
        throw InputError(
            file, line_no,
            "the matrix header row 'covariance_mgon2,<names>' with " +
                std::to_string(ex.parameters.size()) + " names expected");
      for (std::size_t j = 0; j < ex.parameters.size(); ++j) {
        if (f[j + 1] != ex.parameters[j].name)
          throw InputError(file, line_no,
                           "column " + std::to_string(j + 2) + ": name '" +
                               ex.parameters[j].name + "' expected");
      }
      state = kMatrix;
    } else {
      if (row >= ex.parameters.size())
        throw InputError(file, line_no, "more matrix rows than parameters");
      if (f.size() != ex.parameters.size() + 1 ||
          f[0] != ex.parameters[row].name)
        throw InputError(file, line_no,
                         "matrix row '" + ex.parameters[row].name + "' with " +
                             std::to_string(ex.parameters.size()) +
                             " entries expected");
      std::vector<double> r;
      for (std::size_t j = 1; j < f.size(); ++j)
        r.push_back(ParseNumber(f[j], file, line_no, "covariance entry"));
      m.push_back(r);
      ++row;
    }
  }
  if (state != kMatrix || row != ex.parameters.size()) {
    throw InputError(
        file, line_no,
        "incomplete file: " + std::to_string(ex.parameters.size()) +
            " matrix rows expected, got " + std::to_string(row));
  }
  const std::size_t n = ex.parameters.size();
  const double f = MgonToRad(1.0);
  ex.covariance_rad2.resize(n, n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      ex.covariance_rad2(i, j) = m[i][j] * f * f;
  return ex;
}

nlohmann::json CovarianceJson(const NetworkExport& ex) {
  using nlohmann::json;
  json names = json::array(), units = json::array(), entries = json::array();
  for (const ExportParameter& p : ex.parameters) {
    names.push_back(p.name);
    units.push_back("mgon");
    json e = {{"name", p.name},
              {"kind", KindName(p.kind)},
              {"value_gon", RadToGon(p.value_rad)},
              {"sigma_mgon", RadToMgon(p.sigma_rad)}};
    if (p.kind == ExportParameter::Kind::kStation) {
      e["station"] = p.station;
    } else {
      e["set"] = p.set;
      e["from"] = p.from;
      e["to"] = p.to;
    }
    entries.push_back(e);
  }
  const double f = RadToMgon(1.0);
  json matrix = json::array();
  for (Eigen::Index i = 0; i < ex.covariance_rad2.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < ex.covariance_rad2.cols(); ++j)
      row.push_back(ex.covariance_rad2(i, j) * f * f);
    matrix.push_back(row);
  }
  json datum = json::array();
  for (const DatumStation& d : ex.datum) {
    datum.push_back({{"station", d.station},
                     {"orientation_gon", RadToGon(d.orientation_rad)},
                     {"sigma_mgon", RadToMgon(d.sigma_rad)},
                     {"kind", d.sigma_rad > 0.0 ? "weighted" : "fixed"}});
  }
  return {{"campaign", ex.campaign},
          {"variance_factor", ex.variance_factor},
          {"datum", datum},
          {"conditional_on_datum", !ex.datum_sigma_included},
          {"sigma", ex.sigma},
          {"header", ex.header},
          {"parameters", names},
          {"units", units},
          {"matrix", matrix},
          {"entries", entries},
          {"note",
           "matrix in mgon^2; stations (kind station: orientation o, azimuth "
           "= Hz + o) from the joint adjustment, transfers (o_to - o_from) "
           "from the per-ride adjustments; use one group or the other, the "
           "cross terms are not computed (0)"}};
}

std::string GamaLocalXml(const AzimuthExport& az,
                         const std::string& description) {
  const std::size_t n = az.azimuths.size();
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<gama-local xmlns=\"http://www.gnu.org/software/gama/gama-local\">\n"
    << "<network axes-xy=\"ne\" angles=\"left-handed\">\n"
    << "<description>\n"
    << XmlEscape(description) << "\n";
  for (const std::string& h : az.header) o << XmlEscape(h) << ".\n";
  o << "Azimuths (gon, clockwise from north) from the station orientations o "
       "of the IMU azimuth transfer: azimuth(station -> target) = o + "
       "Hz(target). "
       "The covariance matrix is in cc^2 (1 mgon^2 = 100 cc^2). Merge the obs "
       "element into the points-observations of your network; the points need "
       "their coordinates there.\n"
    << "</description>\n"
    << "<points-observations>\n";
  // One azimuth: its standpoint on <obs from>, which every gama-local
  // version reads. Several (one per station): each <azimuth> names its own
  // standpoint, which gama-local reads since its XML schema 1.00 (the
  // parser takes <azimuth from>, defaulting to <obs from>).
  if (n == 1) {
    o << "<obs from=\"" << XmlEscape(az.azimuths[0].from) << "\">\n";
  } else {
    o << "<obs>\n";
  }
  for (const AzimuthObservation& a : az.azimuths) {
    o << "  <azimuth ";
    if (n != 1) o << "from=\"" << XmlEscape(a.from) << "\" ";
    o << "to=\"" << XmlEscape(a.to) << "\" val=\""
      << StrPrintf("%.9f", RadToGon(a.azimuth_rad)) << "\" />\n";
  }
  const double f = RadToMgon(1.0) * kCcPerMgon;
  const std::size_t band = n > 0 ? n - 1 : 0;
  o << "  <cov-mat dim=\"" << n << "\" band=\"" << band << "\">\n";
  for (std::size_t i = 0; i < n; ++i) {
    o << "   ";
    for (std::size_t j = i; j < n && j <= i + band; ++j)
      o << " " << Entry(az.covariance_rad2(i, j) * f * f);
    o << "\n";
  }
  o << "  </cov-mat>\n"
    << "</obs>\n"
    << "</points-observations>\n"
    << "</network>\n"
    << "</gama-local>\n";
  return o.str();
}

std::string Jag3dRefusal(const AzimuthExport& az, int* yaml_line) {
  *yaml_line = 0;
  for (const AzimuthObservation& a : az.azimuths) {
    for (const std::string* name : {&a.from, &a.to}) {
      if (name->find_first_of(" \t") == std::string::npos) continue;
      *yaml_line = a.yaml_line;
      return "JAG3D: the name '" + *name +
             "' has a blank, and JAG3D's flat-file reader splits on blanks "
             "(names are not mapped); rename the station or target, or use "
             "gama-local.xml / covariance.csv";
    }
  }
  const Eigen::MatrixXd& C = az.covariance_rad2;
  for (Eigen::Index i = 0; i < C.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < C.cols(); ++j) {
      const double rho = C(i, j) / std::sqrt(C(i, i) * C(j, j));
      if (std::abs(rho) <= kJag3dMaxCorrelation) continue;
      return "JAG3D: the azimuths " + az.azimuths[i].from + "->" +
             az.azimuths[i].to + " and " + az.azimuths[j].from + "->" +
             az.azimuths[j].to + " are correlated (" + StrPrintf("%+.3f", rho) +
             ") and the flat file carries no correlations; use "
             "gama-local.xml (with its cov-mat) or covariance.csv";
    }
  }
  return "";
}

std::string Jag3dDirections(const AzimuthExport& az,
                            const std::string& campaign_name) {
  int line = 0;
  const std::string refusal = Jag3dRefusal(az, &line);
  if (!refusal.empty()) throw InputError(campaign_name, line, refusal);
  std::ostringstream o;
  o << "# azt: station orientations of campaign '" << campaign_name
    << "' as azimuths, JAG3D flat file (Import > Observations > Directions)\n"
    << "# columns: station target value sigma, both in gon (the project's "
       "angle unit)\n"
    << "# the values are azimuths = o + Hz(target): in the properties of the "
       "imported direction group switch the orientation parameter off (not "
       "estimated, 0)\n";
  for (const std::string& h : az.header) o << "# " << h << "\n";
  o << "# the flat format carries no correlations: this file is written "
       "only for uncorrelated azimuths (|correlation| <= "
    << StrPrintf("%.2f", kJag3dMaxCorrelation)
    << "); correlated ones go through gama-local.xml or covariance.csv\n";
  for (const AzimuthObservation& a : az.azimuths) {
    o << a.from << " " << a.to << " "
      << StrPrintf("%.9f", RadToGon(a.azimuth_rad)) << " "
      << StrPrintf("%.9f", RadToGon(a.sigma_rad)) << "\n";
  }
  return o.str();
}

}  // namespace azt
