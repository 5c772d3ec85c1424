// Sizing fields given as analytic expressions of the coordinates: a small recursive-descent parser that
// compiles the text once into a postfix program, evaluated in forward-mode automatic differentiation.
//
// Why our own parser and not muparser (Debian's libmuparser-dev): the density-weighted energies need the
// gradient of h exactly — the energy gradient is checked against finite differences and drives the
// optimiser's strong-Wolfe line search, and muparser only differentiates numerically (a central difference
// with a fixed step, ~1e-7 relative at best and wrong near kinks and at small scales). Forward mode on dual
// numbers gives the gradient to rounding at the cost of 3 extra lanes per operation; the grammar needed
// (arithmetic, ^, a fixed list of functions, x y z pi e) is ~300 lines and has no dependency to install.
// The parser is safe by construction: no recursion on anything but parentheses and unary operators, whose
// depth is capped, and no evaluation of names other than the listed ones.
//
// Grammar (whitespace anywhere between tokens):
//   expr    := term (('+' | '-') term)*
//   term    := unary (('*' | '/') unary)*
//   unary   := ('-' | '+') unary | power
//   power   := primary ('^' unary)?            right associative: 2^3^2 = 2^9, -x^2 = -(x^2), x^-1 allowed
//   primary := number | name | name '(' expr (',' expr)* ')' | '(' expr ')'
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "hot/core/error.hpp"
#include "sizing_internal.hpp"

namespace hot::detail {

std::string format_point(const double* x, int dim) {
  std::string out = "(";
  char buf[32];
  for (int i = 0; i < dim; ++i) {
    std::snprintf(buf, sizeof buf, "%.17g", x[i]);
    out += (i ? ", " : "") + std::string(buf);
  }
  return out + ")";
}

namespace {

// A value and its gradient in x, y, z.
struct Dual {
  double v = 0;
  double g[3] = {0, 0, 0};
};

// The chain rule for r = f(a) with f'(a) = fp: a zero partial of a stays zero even where f' is infinite
// (sqrt(x^2 + y^2) at the origin in the direction of a constant z, abs at 0), so that a flat direction
// never produces 0 * inf = NaN.
inline void chain(Dual& r, const Dual& a, double fp) {
  for (int i = 0; i < 3; ++i) r.g[i] = a.g[i] == 0 ? 0.0 : a.g[i] * fp;
}
inline void chain2(Dual& r, const Dual& a, double fa, const Dual& b, double fb) {
  for (int i = 0; i < 3; ++i) r.g[i] = (a.g[i] == 0 ? 0.0 : a.g[i] * fa) + (b.g[i] == 0 ? 0.0 : b.g[i] * fb);
}
inline bool constant(const Dual& a) { return a.g[0] == 0 && a.g[1] == 0 && a.g[2] == 0; }

// clang-format off: one line per arity
enum class Fn {
  sqrt,
  cbrt,
  exp,
  log,
  log2,
  log10,
  sin,
  cos,
  tan,
  asin,
  acos,
  atan,
  sinh,
  cosh,
  tanh,
  abs,  // one argument
  min,
  max,
  pow,
  atan2,
  hypot  // two arguments
};
// clang-format on
struct FnName {
  const char* name;
  Fn fn;
  int args;
};
constexpr FnName kFunctions[] = {
    {"sqrt", Fn::sqrt, 1},   {"cbrt", Fn::cbrt, 1},  {"exp", Fn::exp, 1},     {"log", Fn::log, 1},
    {"ln", Fn::log, 1},      {"log2", Fn::log2, 1},  {"log10", Fn::log10, 1}, {"sin", Fn::sin, 1},
    {"cos", Fn::cos, 1},     {"tan", Fn::tan, 1},    {"asin", Fn::asin, 1},   {"acos", Fn::acos, 1},
    {"atan", Fn::atan, 1},   {"sinh", Fn::sinh, 1},  {"cosh", Fn::cosh, 1},   {"tanh", Fn::tanh, 1},
    {"abs", Fn::abs, 1},     {"min", Fn::min, 2},    {"max", Fn::max, 2},     {"pow", Fn::pow, 2},
    {"atan2", Fn::atan2, 2}, {"hypot", Fn::hypot, 2}};

Dual apply(Fn fn, const Dual& a) {
  Dual r;
  const double x = a.v;
  switch (fn) {
    case Fn::sqrt: r.v = std::sqrt(x), chain(r, a, 0.5 / r.v); break;
    case Fn::cbrt: r.v = std::cbrt(x), chain(r, a, 1.0 / (3 * r.v * r.v)); break;
    case Fn::exp: r.v = std::exp(x), chain(r, a, r.v); break;
    case Fn::log: r.v = std::log(x), chain(r, a, 1 / x); break;
    case Fn::log2: r.v = std::log2(x), chain(r, a, 1 / (x * std::log(2.0))); break;
    case Fn::log10: r.v = std::log10(x), chain(r, a, 1 / (x * std::log(10.0))); break;
    case Fn::sin: r.v = std::sin(x), chain(r, a, std::cos(x)); break;
    case Fn::cos: r.v = std::cos(x), chain(r, a, -std::sin(x)); break;
    case Fn::tan: r.v = std::tan(x), chain(r, a, 1 + r.v * r.v); break;
    case Fn::asin: r.v = std::asin(x), chain(r, a, 1 / std::sqrt(1 - x * x)); break;
    case Fn::acos: r.v = std::acos(x), chain(r, a, -1 / std::sqrt(1 - x * x)); break;
    case Fn::atan: r.v = std::atan(x), chain(r, a, 1 / (1 + x * x)); break;
    case Fn::sinh: r.v = std::sinh(x), chain(r, a, std::cosh(x)); break;
    case Fn::cosh: r.v = std::cosh(x), chain(r, a, std::sinh(x)); break;
    case Fn::tanh: r.v = std::tanh(x), chain(r, a, 1 - r.v * r.v); break;
    case Fn::abs: r.v = std::fabs(x), chain(r, a, x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0); break;
    default: break;
  }
  return r;
}

Dual power(const Dual& a, const Dual& b) {
  Dual r;
  r.v = std::pow(a.v, b.v);
  // d(a^b) = b a^(b-1) da + a^b ln(a) db; the second term only where b varies (a may be <= 0 otherwise)
  const double fa = b.v == 0 ? 0.0 : b.v * std::pow(a.v, b.v - 1);
  const double fb = constant(b) ? 0.0 : r.v * std::log(a.v);
  chain2(r, a, fa, b, fb);
  return r;
}

Dual apply(Fn fn, const Dual& a, const Dual& b) {
  Dual r;
  switch (fn) {
    case Fn::min: return a.v <= b.v ? a : b;
    case Fn::max: return a.v >= b.v ? a : b;
    case Fn::pow: return power(a, b);
    case Fn::atan2: {  // atan2(a, b) = angle of (b, a): d = (b da - a db) / (a^2 + b^2)
      r.v = std::atan2(a.v, b.v);
      const double q = a.v * a.v + b.v * b.v;
      chain2(r, a, b.v / q, b, -a.v / q);
      return r;
    }
    case Fn::hypot:
      r.v = std::hypot(a.v, b.v);
      chain2(r, a, a.v / r.v, b, b.v / r.v);
      return r;
    default: return r;
  }
}

enum class OpKind { constant, variable, neg, add, sub, mul, div, pow, fn1, fn2 };
struct Op {
  OpKind kind;
  double value = 0;  // constant
  int index = 0;     // variable: 0 x, 1 y, 2 z
  Fn fn = Fn::sqrt;
};

class Parser {
 public:
  Parser(const std::string& text, int dim) : text_(text), dim_(dim) {}

  std::vector<Op> parse() {
    skip_space();
    if (pos_ == text_.size())
      fail(pos_, "the expression is empty (expected a number or an expression of x, y" +
                     std::string(dim_ == 3 ? ", z" : "") + ")");
    expr();
    skip_space();
    if (pos_ != text_.size())
      fail(pos_, "unexpected '" + std::string(1, text_[pos_]) +
                     "' after a complete expression (expected an operator + - * / ^)");
    return std::move(program_);
  }

 private:
  [[noreturn]] void fail(size_t at, const std::string& what) const {
    throw Error("size expression '" + text_ + "': column " + std::to_string(at + 1) + ": " + what);
  }
  void skip_space() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
  }
  bool accept(char c) {
    skip_space();
    if (pos_ < text_.size() && text_[pos_] == c) {
      ++pos_;
      return true;
    }
    return false;
  }
  std::string found() const {
    return pos_ < text_.size() ? "'" + std::string(1, text_[pos_]) + "'" : "the end of the expression";
  }
  void emit(OpKind kind) { program_.push_back(Op{kind}); }

  void expr() {
    term();
    for (;;) {
      if (accept('+'))
        term(), emit(OpKind::add);
      else if (accept('-'))
        term(), emit(OpKind::sub);
      else
        return;
    }
  }
  void term() {
    unary();
    for (;;) {
      if (accept('*'))
        unary(), emit(OpKind::mul);
      else if (accept('/'))
        unary(), emit(OpKind::div);
      else
        return;
    }
  }
  void unary() {
    if (++depth_ > kMaxDepth) fail(pos_, "the expression is nested too deeply");
    if (accept('-'))
      unary(), emit(OpKind::neg);
    else if (accept('+'))
      unary();
    else
      power();
    --depth_;
  }
  void power() {
    primary();
    if (accept('^')) unary(), emit(OpKind::pow);
  }
  void primary() {
    skip_space();
    const size_t start = pos_;
    if (pos_ == text_.size()) fail(pos_, "expected a number, a name or '(', got the end of the expression");
    const char c = text_[pos_];
    if (c == '(') {
      ++pos_;
      if (++depth_ > kMaxDepth) fail(start, "the expression is nested too deeply");
      expr();
      --depth_;
      if (!accept(')'))
        fail(pos_, "expected ')' to close the '(' at column " + std::to_string(start + 1) + ", got " + found());
      return;
    }
    if ((c >= '0' && c <= '9') || c == '.') return number();
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') return name();
    fail(pos_, "expected a number, a name or '(', got '" + std::string(1, c) + "'");
  }
  void number() {
    const size_t start = pos_;
    auto digits = [&] {
      size_t n = 0;
      while (pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9') ++pos_, ++n;
      return n;
    };
    size_t n = digits();
    if (pos_ < text_.size() && text_[pos_] == '.') ++pos_, n += digits();
    if (n == 0) fail(start, "expected digits in the number '" + text_.substr(start, pos_ - start) + "'");
    // an exponent only when digits follow ("2e" is 2 followed by the constant e: an error below)
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      size_t p = pos_ + 1;
      if (p < text_.size() && (text_[p] == '+' || text_[p] == '-')) ++p;
      if (p < text_.size() && text_[p] >= '0' && text_[p] <= '9') pos_ = p, digits();
    }
    double value = 0;
    const auto [ptr, ec] = std::from_chars(text_.data() + start, text_.data() + pos_, value);
    if (ec != std::errc() || ptr != text_.data() + pos_ || !std::isfinite(value))
      fail(start, "cannot read the number '" + text_.substr(start, pos_ - start) + "'");
    program_.push_back(Op{OpKind::constant, value});
  }
  void name() {
    const size_t start = pos_;
    while (pos_ < text_.size() && (std::isalnum(static_cast<unsigned char>(text_[pos_])) || text_[pos_] == '_')) ++pos_;
    const std::string id = text_.substr(start, pos_ - start);
    skip_space();
    const bool call = pos_ < text_.size() && text_[pos_] == '(';
    if (!call) {
      if (id == "pi") return program_.push_back(Op{OpKind::constant, std::numbers::pi});
      if (id == "e") return program_.push_back(Op{OpKind::constant, std::numbers::e});
      const int index = id == "x" ? 0 : id == "y" ? 1 : id == "z" ? 2 : -1;
      if (index >= 0 && index < dim_) return program_.push_back(Op{OpKind::variable, 0, index});
      for (const FnName& f : kFunctions)
        if (id == f.name) fail(start, "function '" + id + "' needs its argument in parentheses: " + id + "(...)");
      if (index == 2) fail(start, "unknown name 'z': a 2D size is an expression of x and y only");
      fail(start, "unknown name '" + id + "' (expected the variables x, y" + std::string(dim_ == 3 ? ", z" : "") +
                      ", the constants pi, e, or a function call such as sqrt(...))");
    }
    const FnName* f = nullptr;
    for (const FnName& g : kFunctions)
      if (id == g.name) f = &g;
    if (!f)
      fail(start,
           "unknown function '" + id +
               "' (expected one of sqrt cbrt exp log ln log2 log10 sin cos tan asin acos atan sinh cosh tanh abs "
               "min max pow atan2 hypot)");
    const size_t open = pos_;
    ++pos_;  // '('
    if (++depth_ > kMaxDepth) fail(open, "the expression is nested too deeply");
    int args = 0;
    for (;;) {
      expr();
      ++args;
      if (accept(',')) continue;
      if (accept(')')) break;
      fail(pos_, "expected ',' or ')' in the arguments of '" + id + "' (opened at column " + std::to_string(open + 1) +
                     "), got " + found());
    }
    --depth_;
    if (args != f->args)
      fail(start, "function '" + id + "' takes " + std::to_string(f->args) + " argument" + (f->args > 1 ? "s" : "") +
                      ", got " + std::to_string(args));
    program_.push_back(Op{f->args == 1 ? OpKind::fn1 : OpKind::fn2, 0, 0, f->fn});
  }

  static constexpr int kMaxDepth = 200;
  const std::string& text_;
  int dim_;
  size_t pos_ = 0;
  int depth_ = 0;
  std::vector<Op> program_;
};

class ExpressionSizing final : public SizingField {
 public:
  ExpressionSizing(const std::string& text, int dim) : text_(text), dim_(dim), program_(Parser(text, dim).parse()) {
    for (const Op& op : program_) uniform_ = uniform_ && op.kind != OpKind::variable;
    // the stack depth the program needs
    int depth = 0;
    for (const Op& op : program_) {
      depth += op.kind == OpKind::constant || op.kind == OpKind::variable ? 1
               : op.kind == OpKind::neg || op.kind == OpKind::fn1         ? 0
                                                                          : -1;
      stack_size_ = std::max(stack_size_, depth);
    }
    if (uniform_) {  // a constant: check it once
      const double zero[3] = {0, 0, 0};
      size(zero);
    }
  }
  int dim() const override { return dim_; }
  double size(const double* x) const override {
    double g[3];
    return size_and_gradient(x, g);
  }
  double size_and_gradient(const double* x, double* gradient) const override {
    thread_local std::vector<Dual> stack;
    stack.resize(size_t(stack_size_));
    int top = 0;
    for (const Op& op : program_) {
      switch (op.kind) {
        case OpKind::constant: stack[size_t(top++)] = Dual{op.value}; break;
        case OpKind::variable: {
          Dual v{x[op.index]};
          v.g[op.index] = 1;
          stack[size_t(top++)] = v;
          break;
        }
        case OpKind::neg: {
          Dual& a = stack[size_t(top - 1)];
          a.v = -a.v;
          for (double& g : a.g) g = -g;
          break;
        }
        case OpKind::fn1: stack[size_t(top - 1)] = apply(op.fn, stack[size_t(top - 1)]); break;
        default: {
          const Dual b = stack[size_t(--top)];
          Dual& a = stack[size_t(top - 1)];
          Dual r;
          switch (op.kind) {
            case OpKind::add:
              r.v = a.v + b.v;
              for (int i = 0; i < 3; ++i) r.g[i] = a.g[i] + b.g[i];
              break;
            case OpKind::sub:
              r.v = a.v - b.v;
              for (int i = 0; i < 3; ++i) r.g[i] = a.g[i] - b.g[i];
              break;
            case OpKind::mul: r.v = a.v * b.v, chain2(r, a, b.v, b, a.v); break;
            case OpKind::div: r.v = a.v / b.v, chain2(r, a, 1 / b.v, b, -r.v / b.v); break;
            case OpKind::pow: r = power(a, b); break;
            default: r = apply(op.fn, a, b); break;
          }
          a = r;
        }
      }
    }
    const Dual& h = stack[0];
    if (!(h.v > 0) || !std::isfinite(h.v))
      throw Error("size expression '" + text_ + "' is " + std::to_string(h.v) + " at " + format_point(x, dim_) +
                  ": sizes must be positive and finite there");
    for (int i = 0; i < dim_; ++i) {
      if (!std::isfinite(h.g[i]))
        throw Error("size expression '" + text_ + "' has no finite gradient at " + format_point(x, dim_) +
                    " (a kink or singularity of the expression there)");
      gradient[i] = h.g[i];
    }
    return h.v;
  }
  std::string description() const override {
    const size_t a = text_.find_first_not_of(" \t"), b = text_.find_last_not_of(" \t");
    return a == std::string::npos ? text_ : text_.substr(a, b - a + 1);
  }
  bool is_uniform() const override { return uniform_; }

 private:
  std::string text_;
  int dim_;
  std::vector<Op> program_;
  int stack_size_ = 1;
  bool uniform_ = true;
};

}  // namespace

std::unique_ptr<SizingField> make_expression_sizing(const std::string& text, int dim) {
  return std::make_unique<ExpressionSizing>(text, dim);
}

}  // namespace hot::detail
