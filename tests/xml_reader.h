// Test helpers for the network export files: a minimal XML reader (enough
// for what estimator/report/network_export.h writes; xmllint is not needed) and
// the GNU Gama local file read back into azimuths and a full matrix.
#ifndef AZT_TESTS_XML_READER_H_
#define AZT_TESTS_XML_READER_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cctype>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace azt {
namespace test {

// ---- A minimal XML reader, enough to check what GamaLocalXml writes: ----
// elements with attributes and text, properly nested, entities decoded.
struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<XmlElement> children;
  const XmlElement* Child(const std::string& n) const {
    for (const XmlElement& c : children)
      if (c.name == n) return &c;
    return nullptr;
  }
};

inline std::string Decode(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      o += s[i];
      continue;
    }
    const std::size_t e = s.find(';', i);
    if (e == std::string::npos) throw std::runtime_error("bad entity");
    const std::string ent = s.substr(i + 1, e - i - 1);
    const std::map<std::string, char> known = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    if (!known.count(ent)) throw std::runtime_error("unknown entity " + ent);
    o += known.at(ent);
    i = e;
  }
  return o;
}

class XmlReader {
 public:
  explicit XmlReader(std::string s) : s_(std::move(s)) {}
  XmlElement Document() {
    Skip();
    if (s_.compare(p_, 5, "<?xml") == 0) {
      p_ = s_.find("?>", p_);
      if (p_ == std::string::npos) throw std::runtime_error("bad prolog");
      p_ += 2;
    }
    Skip();
    XmlElement root = Element();
    Skip();
    if (p_ != s_.size()) throw std::runtime_error("content after the root");
    return root;
  }

 private:
  void Skip() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_])))
      ++p_;
  }
  std::string Name() {
    const std::size_t b = p_;
    while (p_ < s_.size() &&
           (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '-' ||
            s_[p_] == '_' || s_[p_] == ':'))
      ++p_;
    if (p_ == b)
      throw std::runtime_error("a name expected at " + std::to_string(b));
    return s_.substr(b, p_ - b);
  }
  XmlElement Element() {
    if (s_[p_] != '<') throw std::runtime_error("'<' expected");
    ++p_;
    XmlElement e;
    e.name = Name();
    for (;;) {
      Skip();
      if (s_.compare(p_, 2, "/>") == 0) {
        p_ += 2;
        return e;
      }
      if (s_[p_] == '>') {
        ++p_;
        break;
      }
      const std::string key = Name();
      Skip();
      if (s_[p_] != '=') throw std::runtime_error("'=' expected");
      ++p_;
      Skip();
      const char q = s_[p_];
      if (q != '"' && q != '\'') throw std::runtime_error("quote expected");
      const std::size_t end = s_.find(q, p_ + 1);
      if (end == std::string::npos) throw std::runtime_error("open attribute");
      if (e.attributes.count(key)) throw std::runtime_error("attribute twice");
      e.attributes[key] = Decode(s_.substr(p_ + 1, end - p_ - 1));
      p_ = end + 1;
    }
    for (;;) {
      const std::size_t lt = s_.find('<', p_);
      if (lt == std::string::npos)
        throw std::runtime_error("unclosed " + e.name);
      e.text += Decode(s_.substr(p_, lt - p_));
      p_ = lt;
      if (s_.compare(p_, 2, "</") == 0) {
        p_ += 2;
        if (Name() != e.name) throw std::runtime_error("mismatched </>");
        Skip();
        if (s_[p_] != '>') throw std::runtime_error("'>' expected");
        ++p_;
        return e;
      }
      if (s_.compare(p_, 4, "<!--") == 0) {
        p_ = s_.find("-->", p_);
        if (p_ == std::string::npos) throw std::runtime_error("open comment");
        p_ += 3;
        continue;
      }
      e.children.push_back(Element());
    }
  }
  std::string s_;
  std::size_t p_ = 0;
};

// ---- The Gama file read back: azimuths and the full matrix (cc^2). ----
struct GamaRead {
  std::vector<std::string> from, to;
  std::vector<double> val_gon;
  Eigen::MatrixXd cov_cc2;
};

inline GamaRead ReadGama(const std::string& xml) {
  const XmlElement root = XmlReader(xml).Document();
  EXPECT_EQ(root.name, "gama-local");
  EXPECT_EQ(root.attributes.at("xmlns"),
            "http://www.gnu.org/software/gama/gama-local");
  const XmlElement* net = root.Child("network");
  EXPECT_NE(net, nullptr);
  EXPECT_EQ(net->attributes.at("axes-xy"), "ne");
  EXPECT_EQ(net->attributes.at("angles"), "left-handed");  // clockwise
  const XmlElement* po = net->Child("points-observations");
  EXPECT_NE(po, nullptr);
  const XmlElement* obs = po->Child("obs");
  EXPECT_NE(obs, nullptr);
  GamaRead g;
  const XmlElement* cov = nullptr;
  for (const XmlElement& c : obs->children) {
    if (c.name == "azimuth") {
      EXPECT_EQ(cov, nullptr) << "cov-mat must follow the observations";
      // The standpoint: the azimuth's own, else the cluster's.
      const auto f = c.attributes.find("from");
      EXPECT_TRUE(f != c.attributes.end() || obs->attributes.count("from"));
      g.from.push_back(f != c.attributes.end() ? f->second
                                               : obs->attributes.at("from"));
      g.to.push_back(c.attributes.at("to"));
      g.val_gon.push_back(std::stod(c.attributes.at("val")));
    } else if (c.name == "cov-mat") {
      cov = &c;
    } else {
      ADD_FAILURE() << "unexpected element " << c.name;
    }
  }
  EXPECT_NE(cov, nullptr);
  const int dim = std::stoi(cov->attributes.at("dim"));
  const int band = std::stoi(cov->attributes.at("band"));
  EXPECT_EQ(dim, static_cast<int>(g.val_gon.size()));
  EXPECT_GE(band, 0);
  EXPECT_LE(band, dim - 1);
  std::istringstream in(cov->text);
  g.cov_cc2 = Eigen::MatrixXd::Zero(dim, dim);
  for (int i = 0; i < dim; ++i) {
    for (int j = i; j < dim && j <= i + band; ++j) {
      double v = 0.0;
      EXPECT_TRUE(static_cast<bool>(in >> v)) << "entry " << i << "," << j;
      g.cov_cc2(i, j) = g.cov_cc2(j, i) = v;
    }
  }
  std::string rest;
  EXPECT_FALSE(static_cast<bool>(in >> rest)) << "extra entries: " << rest;
  return g;
}

}  // namespace test
}  // namespace azt

#endif  // AZT_TESTS_XML_READER_H_
