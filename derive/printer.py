"""A small SymPy-to-CasADi printer.

SymPy's lambdify to CasADi mishandles sign, Piecewise and Heaviside, and a
``math.sin`` applied to a CasADi symbol silently gives nan (model.md section 9),
so the generated code is printed by this printer, which knows exactly the
functions it supports and refuses anything else.
"""

from __future__ import annotations

import sympy as sp
from sympy.printing.str import StrPrinter

_FUNCTIONS = {
    "sin": "ca.sin",
    "cos": "ca.cos",
    "tan": "ca.tan",
    "asin": "ca.asin",
    "acos": "ca.acos",
    "atan": "ca.atan",
    "sinh": "ca.sinh",
    "cosh": "ca.cosh",
    "tanh": "ca.tanh",
    "exp": "ca.exp",
    "log": "ca.log",
    "sign": "ca.sign",
    "Abs": "ca.fabs",
}


class CasadiPrinter(StrPrinter):
    """Print SymPy expressions as Python source that builds CasADi SX expressions."""

    def _print_Function(self, expr):
        name = type(expr).__name__
        if name in _FUNCTIONS:
            return f"{_FUNCTIONS[name]}({', '.join(self._print(a) for a in expr.args)})"
        raise ValueError(f"the CasADi printer does not support the function {name!r}")

    _print_sign = _print_Function
    _print_Abs = _print_Function

    def _print_atan2(self, expr):
        return f"ca.atan2({self._print(expr.args[0])}, {self._print(expr.args[1])})"

    def _print_Max(self, expr):
        return self._fold("ca.fmax", expr.args)

    def _print_Min(self, expr):
        return self._fold("ca.fmin", expr.args)

    def _fold(self, fn, args):
        out = self._print(args[0])
        for arg in args[1:]:
            out = f"{fn}({out}, {self._print(arg)})"
        return out

    def _print_Heaviside(self, expr):
        x = self._print(expr.args[0])
        h0 = expr.args[1] if len(expr.args) > 1 else sp.Rational(1, 2)
        return f"ca.if_else({x} > 0, 1, ca.if_else({x} < 0, 0, {self._print(h0)}))"

    def _print_Piecewise(self, expr):
        *pieces, (last_value, last_cond) = expr.args
        if last_cond != sp.true:
            raise ValueError("a Piecewise printed for CasADi needs a final (value, True) branch")
        out = f"({self._print(last_value)})"
        for value, cond in reversed(pieces):
            out = f"ca.if_else({self._print(cond)}, {self._print(value)}, {out})"
        return out

    def _print_Relational(self, expr):
        ops = {"<": "ca.lt", "<=": "ca.le", ">": "ca.gt", ">=": "ca.ge", "==": "ca.eq", "!=": "ca.ne"}
        return f"{ops[expr.rel_op]}({self._print(expr.lhs)}, {self._print(expr.rhs)})"

    def _print_And(self, expr):
        return self._fold("ca.logic_and", expr.args)

    def _print_Or(self, expr):
        return self._fold("ca.logic_or", expr.args)

    def _print_Not(self, expr):
        return f"ca.logic_not({self._print(expr.args[0])})"

    def _print_Pow(self, expr, rational=False):
        base, exp = expr.args
        b = self.parenthesize(base, sp.printing.precedence.PRECEDENCE["Pow"])
        if exp == sp.Rational(1, 2):
            return f"ca.sqrt({self._print(base)})"
        if exp == -sp.Rational(1, 2):
            return f"1/ca.sqrt({self._print(base)})"
        if exp.is_Integer and exp < 0:
            if exp == -1:
                return f"1/{b}"
            return f"1/{b}**{-int(exp)}"
        if exp.is_Integer:
            return f"{b}**{int(exp)}"
        if exp.is_Rational:
            return f"{b}**({int(exp.p)}/{int(exp.q)})"
        return f"{b}**{self.parenthesize(exp, sp.printing.precedence.PRECEDENCE['Pow'])}"

    def _print_Rational(self, expr):
        return f"({int(expr.p)}/{int(expr.q)})"

    def _print_Half(self, expr):
        return "(1/2)"

    def _print_Float(self, expr):
        return repr(float(expr))

    def _print_Pi(self, expr):
        return "ca.pi"

    def _print_Exp1(self, expr):
        return "ca.exp(1)"

    def _print_BooleanTrue(self, expr):
        return "1"

    def _print_BooleanFalse(self, expr):
        return "0"

    def _print_Infinity(self, expr):
        return "ca.inf"

    def _print_NaN(self, expr):
        raise ValueError("refusing to print nan into generated code")


def casadi_code(expr: sp.Expr) -> str:
    """Python source that builds an expression with CasADi.

    Parameters
    ----------
    expr : sympy.Expr
        The expression; only the functions the printer knows are accepted.

    Returns
    -------
    str
        Python source in terms of ``ca`` (``import casadi as ca``).

    Raises
    ------
    ValueError
        For a function the printer does not support, or a nan.
    """
    return CasadiPrinter().doprint(expr)
