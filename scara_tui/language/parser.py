"""Hand-written recursive-descent parser of the robot language.

:func:`parse` reads a whole program and reports *every* syntax error in one pass: an error
abandons the rest of its line only (recovery at line boundaries), and parsing goes on with
the next line. It never raises anything but :class:`~scara_tui.language.diagnostics.ProgramError`.

Grammar (one statement per line; keywords case-insensitive)::

    statement  := NAME "=" expr
                | MOVE expr {"," expr} | GO expr | JUMP expr [LIMZ (expr | AUTO)] | HOME
                | LIMZ (expr | AUTO) | (SPEED | ACCEL | SPEEDS | ACCELS | DELAY) expr
                | PRINT [item {"," item}] | DISPLAY | PAYLOAD expr ["," expr]
                | CP (ON | OFF) | POINTS STRING
                | PALLET expr "," expr "," expr "," expr "," expr "," expr
                | FOR NAME "=" expr TO expr [STEP expr]   ...   NEXT [NAME]
    expr       := term {("+" | "-") term}
    term       := unary {("*" | "/" | MOD) unary}
    unary      := ("-" | "+") unary | power
    power      := postfix ["^" unary]
    postfix    := primary {HAND | ":" AXIS "(" expr ")"}
    primary    := NUMBER | "(" expr ")" | HERE | FUNCTION "(" [expr {"," expr}] ")" | NAME
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field

from scara_tui.language import ast
from scara_tui.language.diagnostics import Diagnostic, Failure, ProgramError, closest
from scara_tui.language.lexer import tokenize_bounded
from scara_tui.language.tokens import AXES, FUNCTION_SIGNATURES, FUNCTIONS, RESERVED, STATEMENTS, Kind, Token

#: Deepest nesting in one expression -- of parentheses, signs, powers, calls, hands (/L /R),
#: coordinate replacements (:Z(...)) and point arithmetic alike -- and of FOR loops.
MAX_EXPRESSION_DEPTH = 60
MAX_LOOP_DEPTH = 16
#: Most operands (numbers, names, HERE, calls) in one expression, counting those inside its
#: parentheses and function arguments: a long chain such as 1+1+1... is a deep tree too.
MAX_EXPRESSION_OPERANDS = 256
#: Stop collecting after this many syntax errors (binary files would give thousands).
MAX_DIAGNOSTICS = 50


@dataclass
class _OpenLoop:
    header: Token
    var: str
    start: ast.Expr | None
    stop: ast.Expr | None
    step: ast.Expr | None
    body: list[ast.Statement] = field(default_factory=list)
    broken: bool = False


def parse(text: str, file: str = "<program>") -> ast.Program:
    """Parse a whole program.

    Raises
    ------
    ProgramError
        With one diagnostic per syntax error found (at most :data:`MAX_DIAGNOSTICS`).
    """
    program, diags = parse_collecting(text, file)
    if diags:
        raise ProgramError(diags, text)
    return program


def parse_collecting(text: str, file: str = "<program>") -> tuple[ast.Program, list[Diagnostic]]:
    """Parse and return the program (the lines that parsed) with every diagnostic."""
    # The lexer builds the first MAX_DIAGNOSTICS of its diagnostics and counts the rest: the
    # first MAX_DIAGNOSTICS of all (in order) are among them and the parser's.
    tokens, lex_diags, lex_more = tokenize_bounded(text, file, MAX_DIAGNOSTICS)
    parser = _Parser(tokens, file, lex_diags)
    statements = parser.program()
    diags = sorted(parser.diags, key=lambda d: (d.line, d.column))
    if len(diags) + lex_more > MAX_DIAGNOSTICS:
        extra = len(diags) + lex_more - MAX_DIAGNOSTICS
        last = diags[MAX_DIAGNOSTICS - 1]
        diags = diags[:MAX_DIAGNOSTICS] + [Diagnostic(
            file, last.line, 0, f"{extra} more error(s) not shown",
            "is this a program file? fix the errors above first")]
    return ast.Program(file, tuple(statements), text), diags


class _Parser:
    def __init__(self, tokens: list[Token], file: str, diags: list[Diagnostic]) -> None:
        self.tokens = tokens
        self.pos = 0
        self.file = file
        self.diags = list(diags)
        self.depth = 0
        self.operands = 0
        # The height of each node built in the current top-level expression, by id (with the node,
        # which keeps the id its own): how deep evaluating it recurses. Postfixes build their nodes
        # in a loop, so the parser's own depth does not see them; the height does.
        self.heights: dict[int, tuple[ast.Expr, int]] = {}

    # ------------------------------------------------------------ utilities
    @property
    def tok(self) -> Token:
        return self.tokens[self.pos]

    def peek(self, offset: int = 1) -> Token:
        return self.tokens[min(self.pos + offset, len(self.tokens) - 1)]

    def advance(self) -> Token:
        tok = self.tokens[self.pos]
        if tok.kind is not Kind.EOF:
            self.pos += 1
        return tok

    def fail(self, tok: Token, message: str, hint: str | None = None, length: int | None = None) -> Failure:
        return Failure(Diagnostic(self.file, tok.line, tok.column, message, hint,
                                length=length if length is not None else max(1, len(tok.text))))

    def is_op(self, text: str) -> bool:
        return self.tok.kind is Kind.OP and self.tok.text == text

    def is_word(self, word: str) -> bool:
        return self.tok.kind is Kind.NAME and self.tok.upper == word

    def optional_expression(self, introduced: bool, auto: bool = False) -> ast.Expr | ast.Auto | None:
        """An optional clause: when ``introduced`` (the current token is its keyword or comma),
        skip that token and parse the value after it (a :meth:`limz_height` when ``auto``); else None."""
        if not introduced:
            return None
        self.advance()
        return self.limz_height() if auto else self.expression()

    def limz_height(self) -> ast.Expr | ast.Auto:
        """A LIMZ height: an expression (mm), or the word AUTO (the planner chooses it)."""
        if not self.is_word("AUTO"):
            return self.expression()
        tok = self.advance()
        return ast.Auto(tok.line, tok.column)

    def expect_op(self, text: str, what: str) -> Token:
        if not self.is_op(text):
            raise self.fail(self.tok, f"expected '{text}' {what}, found {self.tok.describe()}")
        return self.advance()

    def expect_word(self, word: str, what: str) -> Token:
        if not self.is_word(word):
            hint = None
            if self.tok.kind is Kind.NAME and closest(self.tok.text, [word]):
                hint = f"did you mean {word}?"
            raise self.fail(self.tok, f"expected {word} {what}, found {self.tok.describe()}", hint)
        return self.advance()

    def skip_line(self) -> None:
        while self.tok.kind not in (Kind.NEWLINE, Kind.EOF):
            self.advance()

    def line_has_error_token(self) -> bool:
        i = self.pos
        while self.tokens[i].kind not in (Kind.NEWLINE, Kind.EOF):
            if self.tokens[i].kind is Kind.ERROR:
                return True
            i += 1
        return False

    # -------------------------------------------------------------- program
    def program(self) -> list[ast.Statement]:
        top: list[ast.Statement] = []
        self._top = top
        loops: list[_OpenLoop] = []
        while self.tok.kind is not Kind.EOF:
            if self.tok.kind is Kind.NEWLINE:
                self.advance()
                continue
            first = self.tok
            starts_for = first.kind is Kind.NAME and first.upper == "FOR"
            if self.line_has_error_token():
                if starts_for:
                    loops.append(_OpenLoop(first, "", None, None, None, broken=True))
                elif first.kind is Kind.NAME and first.upper == "NEXT" and loops:
                    self._close_loop(loops, top, None, first)
                self.skip_line()
                continue
            try:
                result = self.statement(loops)
                if self.tok.kind not in (Kind.NEWLINE, Kind.EOF):
                    raise self._trailing()
            except Failure as failure:
                self.diags.append(failure.diag)
                if starts_for:
                    loops.append(_OpenLoop(first, "", None, None, None, broken=True))
                self.skip_line()
                continue
            if isinstance(result, _OpenLoop):
                if len(loops) >= MAX_LOOP_DEPTH:
                    self.diags.append(Diagnostic(self.file, first.line, first.column,
                                                 f"loops nested more than {MAX_LOOP_DEPTH} deep", length=3))
                    result.broken = True
                loops.append(result)
            elif result is not None:
                (loops[-1].body if loops else top).append(result)
        for loop in reversed(loops):
            if not loop.broken:
                self.diags.append(Diagnostic(
                    self.file, loop.header.line, loop.header.column,
                    f"FOR {loop.var} has no matching NEXT", f"end the loop with NEXT {loop.var}", length=3))
        return top

    def _trailing(self) -> Failure:
        tok = self.tok
        hint = None
        if tok.kind is Kind.NAME:
            guess = closest(tok.text, ("LIMZ", "TO", "STEP", "ON", "OFF"))
            if guess:
                hint = f"did you mean {guess}?"
            else:
                hint = "one statement per line; separate a list with commas"
        elif tok.kind is Kind.STRING:
            hint = "separate PRINT items with commas"
        return self.fail(tok, f"unexpected {tok.describe()} after the end of the statement", hint)

    def _close_loop(self, loops: list[_OpenLoop], top: list[ast.Statement],
                    name: Token | None, next_tok: Token) -> None:
        loop = loops.pop()
        if loop.broken:
            return
        if name is not None and name.upper != loop.var.upper():
            self.diags.append(Diagnostic(
                self.file, name.line, name.column,
                f"NEXT {name.text} does not match FOR {loop.var} on line {loop.header.line}",
                f"loops close innermost first: write NEXT {loop.var}", length=len(name.text)))
        node = ast.For(loop.header.line, loop.header.column, loop.var, loop.start, loop.stop,
                       loop.step, tuple(loop.body))
        (loops[-1].body if loops else top).append(node)

    # ------------------------------------------------------------ statements
    def statement(self, loops: list[_OpenLoop]) -> ast.Statement | _OpenLoop | None:
        tok = self.tok
        if tok.kind is not Kind.NAME:
            hint = None
            if tok.kind is Kind.NUMBER:
                hint = "line numbers are not used; start the line with a statement"
            raise self.fail(tok, f"a statement starts with a keyword or a name, not {tok.describe()}", hint)
        word = tok.upper
        if word in STATEMENTS and not (self.peek().kind is Kind.OP and self.peek().text == "="):
            return self._keyword_statement(word, tok, loops)
        if self.peek().kind is Kind.OP and self.peek().text == "=":
            return self._assignment(tok)
        guess = closest(tok.text, STATEMENTS)
        hint = f"did you mean {guess}?" if guess else (
            f"statements are {', '.join(STATEMENTS)}; or assign with {tok.text} = ...")
        raise self.fail(tok, f"unknown statement '{tok.text}'", hint)

    def _assignment(self, tok: Token) -> ast.Assign:
        if tok.upper in RESERVED:
            raise self.fail(tok, f"'{tok.text}' is a reserved word and cannot be assigned",
                            "choose another name for the variable or point")
        self.advance()
        self.advance()  # "="
        value = self.expression()
        return ast.Assign(tok.line, tok.column, tok.text, value)

    def _keyword_statement(self, word: str, tok: Token,
                           loops: list[_OpenLoop]) -> ast.Statement | _OpenLoop | None:
        self.advance()
        line, col = tok.line, tok.column
        if word == "MOVE":
            targets = [self.expression()]
            while self.is_op(","):
                self.advance()
                targets.append(self.expression())
            return ast.Move(line, col, tuple(targets))
        if word == "GO":
            return ast.Go(line, col, self.expression())
        if word == "JUMP":
            target = self.expression()
            return ast.Jump(line, col, target, self.optional_expression(self.is_word("LIMZ"), auto=True))
        if word in ("HOME", "DISPLAY"):
            return ast.Home(line, col) if word == "HOME" else ast.Display(line, col)
        if word in ("SPEED", "ACCEL", "SPEEDS", "ACCELS", "LIMZ"):
            return ast.Setting(line, col, word, self.limz_height() if word == "LIMZ" else self.expression())
        if word == "DELAY":
            return ast.Delay(line, col, self.expression())
        if word == "PRINT":
            return self._print(line, col)
        if word == "PAYLOAD":
            mass = self.expression()
            return ast.Payload(line, col, mass, self.optional_expression(self.is_op(",")))
        if word == "CP":
            if self.is_word("ON") or self.is_word("OFF"):
                return ast.ContinuousPath(line, col, self.advance().upper == "ON")
            raise self.fail(self.tok, f"expected ON or OFF after CP, found {self.tok.describe()}",
                            "CP ON blends consecutive MOVEs into one path; CP OFF stops at each")
        if word == "POINTS":
            if self.tok.kind is not Kind.STRING:
                raise self.fail(self.tok, f"expected a file name in double quotes after POINTS, "
                                          f"found {self.tok.describe()}", 'for example POINTS "cell2.yaml"')
            return ast.PointsFile(line, col, str(self.advance().value))
        if word == "PALLET":
            parts = [self.expression()]
            for _ in range(5):
                self.expect_op(",", "between PALLET's six values (n, first, row end, column end, columns, rows)")
                parts.append(self.expression())
            return ast.PalletDef(line, col, *parts)
        if word == "FOR":
            return self._for(tok)
        if word == "NEXT":
            name = None
            if self.tok.kind is Kind.NAME:
                name = self.advance()
            if self.tok.kind not in (Kind.NEWLINE, Kind.EOF):
                raise self._trailing()
            if not loops:
                raise self.fail(tok, "NEXT without a FOR", "every NEXT closes a FOR above it")
            self._close_loop(loops, self._top, name, tok)
            return None
        raise self.fail(tok, f"'{tok.text}' is not a statement")  # pragma: no cover

    def _print(self, line: int, col: int) -> ast.Print:
        items: list[ast.Expr] = []
        if self.tok.kind in (Kind.NEWLINE, Kind.EOF):
            return ast.Print(line, col, ())
        while True:
            if self.tok.kind is Kind.STRING:
                t = self.advance()
                items.append(ast.Text(t.line, t.column, str(t.value)))
            else:
                items.append(self.expression())
            if not self.is_op(","):
                break
            self.advance()
        return ast.Print(line, col, tuple(items))

    def _for(self, tok: Token) -> _OpenLoop:
        if self.tok.kind is not Kind.NAME:
            raise self.fail(self.tok, f"expected the loop variable after FOR, found {self.tok.describe()}",
                            "for example FOR I = 1 TO 10")
        var = self.advance()
        if var.upper in RESERVED:
            raise self.fail(var, f"'{var.text}' is a reserved word and cannot be a loop variable")
        self.expect_op("=", "after the loop variable")
        start = self.expression()
        self.expect_word("TO", "after the loop's start value")
        stop = self.expression()
        return _OpenLoop(tok, var.text, start, stop, self.optional_expression(self.is_word("STEP")))

    # ----------------------------------------------------------- expressions
    def expression(self) -> ast.Expr:
        if self.depth == 0:
            self.operands = 0
            self.heights.clear()
        with self._nested(self.tok, "split it with a variable"):
            return self._additive()

    # _additive and _term spell out the same loop: one shared helper would put two more frames
    # on the stack per nesting level, and nesting is bounded by the stack (MAX_EXPRESSION_DEPTH)
    def _additive(self) -> ast.Expr:
        left = self._term()
        while self.tok.kind is Kind.OP and self.tok.text in "+-":
            op = self.advance()
            left = self._built(op, ast.Binary(op.line, op.column, op.text, left, self._term()))
        return left

    def _term(self) -> ast.Expr:
        left = self._unary()
        while (self.tok.kind is Kind.OP and self.tok.text in "*/") or self.is_word("MOD"):
            op = self.advance()
            left = self._built(op, ast.Binary(op.line, op.column, op.upper, left, self._unary()))
        return left

    def _unary(self) -> ast.Expr:
        if self.tok.kind is Kind.OP and self.tok.text in "+-":
            op = self.advance()
            with self._nested(op):
                return self._built(op, ast.Unary(op.line, op.column, op.text, self._unary()))
        return self._power()

    def _power(self) -> ast.Expr:
        base = self._postfix()
        if self.is_op("^"):
            op = self.advance()
            with self._nested(op):
                return self._built(op, ast.Binary(op.line, op.column, "^", base, self._unary()))
        return base

    @contextmanager
    def _nested(self, at: Token, hint: str | None = None) -> Iterator[None]:
        """One nesting level deeper for the ``with`` block, refused at ``at`` past
        :data:`MAX_EXPRESSION_DEPTH` (a context manager: no stack frame per level)."""
        self.depth += 1
        try:
            if self.depth > MAX_EXPRESSION_DEPTH:
                raise self.fail(at, f"expression nested more than {MAX_EXPRESSION_DEPTH} deep", hint)
            yield
        finally:
            self.depth -= 1

    def _built(self, at: Token, node: ast.Expr) -> ast.Expr:
        """``node``, just built, with its height recorded; refused at ``at`` when evaluating it
        would nest deeper than :data:`MAX_EXPRESSION_DEPTH`.

        A node's height is one more than its tallest child's, but for the left operand of a
        binary operator: a left-associative chain (``1 + 2 + 3``) is evaluated in a loop
        (:func:`~scara_tui.language.expressions.evaluate`), so it adds no depth.
        """
        height = self._height
        if isinstance(node, ast.Binary):
            tall = max(height(node.left), 1 + height(node.right))
        elif isinstance(node, (ast.Unary, ast.WithHand)):
            tall = 1 + height(node.operand)
        elif isinstance(node, ast.SetCoordinate):
            tall = 1 + max(height(node.operand), height(node.value))
        else:  # ast.Call
            tall = 1 + max((height(arg) for arg in node.args), default=0)  # type: ignore[attr-defined]
        if tall > MAX_EXPRESSION_DEPTH:
            raise self.fail(at, f"expression nested more than {MAX_EXPRESSION_DEPTH} deep",
                            "split it with a variable")
        self.heights[id(node)] = (node, tall)
        return node

    def _height(self, node: ast.Expr) -> int:
        """The recorded height of ``node`` (1 for a leaf: a number, a name, HERE)."""
        entry = self.heights.get(id(node))
        return entry[1] if entry is not None and entry[0] is node else 1

    def _postfix(self) -> ast.Expr:
        node = self._primary()
        while True:
            if self.tok.kind is Kind.HAND:
                hand = self.advance()
                node = self._built(hand, ast.WithHand(hand.line, hand.column, node, str(hand.value)))
            elif self.is_op(":"):
                colon = self.advance()
                axis = self.tok
                if axis.kind is not Kind.NAME or axis.upper not in AXES:
                    raise self.fail(axis, f"expected X, Y, Z or U after ':', found {axis.describe()}",
                                    "P1 :Z(100) is P1 with its height set to 100 mm")
                self.advance()
                self.expect_op("(", f"after :{axis.text}")
                value = self.expression()
                self.expect_op(")", f"to close :{axis.text}(")
                node = self._built(colon, ast.SetCoordinate(colon.line, colon.column, node, axis.upper, value))
            else:
                return node

    def _primary(self) -> ast.Expr:
        tok = self.tok
        if tok.kind in (Kind.NUMBER, Kind.NAME):
            self.operands += 1
            if self.operands > MAX_EXPRESSION_OPERANDS:
                raise self.fail(tok, f"expression has more than {MAX_EXPRESSION_OPERANDS} operands",
                                "split it with a variable: A = the first part, then A = A + the rest")
        if tok.kind is Kind.NUMBER:
            self.advance()
            return ast.Number(tok.line, tok.column, float(tok.value))  # type: ignore[arg-type]
        if tok.kind is Kind.OP and tok.text == "(":
            self.advance()
            inner = self.expression()
            self.expect_op(")", f"to close the '(' at column {tok.column}")
            return inner
        if tok.kind is Kind.NAME:
            if tok.upper == "HERE":
                self.advance()
                return ast.Here(tok.line, tok.column)
            if self.peek().kind is Kind.OP and self.peek().text == "(":
                return self._call(tok)
            if tok.upper in RESERVED:
                raise self.fail(tok, f"expected a value, found the keyword {tok.upper}",
                                "is a value missing before it?")
            self.advance()
            return ast.Name(tok.line, tok.column, tok.text)
        if tok.kind is Kind.STRING:
            raise self.fail(tok, "text in double quotes is only allowed in PRINT and POINTS")
        if tok.kind is Kind.HAND:
            raise self.fail(tok, f"the hand {tok.text} must follow a point, e.g. P1 {tok.text}")
        raise self.fail(tok, f"expected a value (a number, a name or '('), found {tok.describe()}")

    def _call(self, tok: Token) -> ast.Call:
        name = tok.upper
        if name not in FUNCTIONS:
            guess = closest(tok.text, FUNCTIONS)
            hint = f"did you mean {guess}?" if guess else "functions are " + ", ".join(FUNCTIONS)
            raise self.fail(tok, f"unknown function '{tok.text}'", hint)
        self.advance()
        open_paren = self.advance()
        args: list[ast.Expr] = []
        if not self.is_op(")"):
            args.append(self.expression())
            while self.is_op(","):
                self.advance()
                args.append(self.expression())
        self.expect_op(")", f"to close {tok.text}( at column {open_paren.column}")
        low, high = FUNCTIONS[name]
        if not low <= len(args) <= high:
            wanted = str(low) if low == high else f"{low} to {high}"
            signature = FUNCTION_SIGNATURES.get(name, f"{name}(value)")
            raise self.fail(tok, f"{name} takes {wanted} argument(s), got {len(args)}",
                            f"write {signature}", length=len(tok.text))
        return self._built(tok, ast.Call(tok.line, tok.column, name, tuple(args)))
