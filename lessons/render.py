"""A lesson's Markdown turned into blocks the app can show: text, displayed equations and the note's remarks.

A line of the Markdown body that holds only a placeholder becomes a block of its own:

=============================================  ===========================================================
``{{eq: derive:zG2}}``                         the step, with its default left-hand side and equation number
``{{eq: derive:H[1,2] | H_{12}(\theta_2)}}``   an entry, with the left-hand side given (LaTeX)
``{{model: horizontal}}``                      Γ = W K of that model, as a table of W's columns
``{{note: (36)}}``                             the remarks of ``dynamics.model.note_forms`` on printed
equation
``{{slip: §3.2}}``                             a slip of the note's prose (``note_forms.TEXT_SLIPS``)
``{{glossary: q1 qd1 zz1 ...}}``               a table of symbols: what to type, meaning, unit, default
``{{base: standard}}``                         the rank test on that model: rank and base parameters
``{{energy: vertical_friction}}``              E + U = h K and q̇ᵀF = π K of that model, as a table
``{{cost: 4}}``                                operations per Γ of both routes for arms of 1 to 4 joints
``{{math: \\Gamma = ...}}``                   a formula written by hand (for definitions, not results)
``{{exercise: zG2}}``                          the lesson's exercise of that id, asked here (before the
                                               equations that give its answer away: ``lessons.spoilers``)
=============================================  ===========================================================

An exercise without a placeholder is asked after the whole lesson.

``render(lesson, language)`` writes what it adds to the prose (tables' headers, the glossary's meanings,
the note's remarks, equations' labels) in that language (``lessons.i18n``); the lesson's own texts come
from its edition (``lessons.editions``), the equations and numbers are the same in every language.

Everything else is Markdown text, kept as it is (the app's Markdown has no math: write θ1, θ̇1, n1² in
Unicode in the prose, and put formulas in placeholders). References are those of ``lessons.refs``.
"""

from __future__ import annotations

import re
from dataclasses import fields

import sympy as sp

from dynamics import Params, base_parameters
from dynamics.model.derivation import appendix, derive
from dynamics.model.glossary import GLOSSARY
from dynamics.model.linear_form import regressor
from dynamics.model.linear_models import MODELS, parameter_names
from dynamics.model.note_forms import TEXT_SLIPS, by_equation
from dynamics.model.printing import latex, note_latex
from dynamics.model.symbols import Sym

from .content import Block, ContentError, LessonSource
from .i18n import DEFAULT, ENGLISH, N_, Translator, translator
from .names import typed_of, unicode_of
from .refs import ReferenceError_, resolve, route_steps
from .wrap import matrix_rows, table, wrapped

# Left-hand sides of the derivation's steps, as the note writes them.
LHS: dict[str, str] = {
    "zG1": r"z_{G_1}",
    "zG2": r"z_{G_2}",
    "U_c": r"U",
    "U": r"U",
    "omega1": r"{}^{1}\omega_{1}",
    "J1": r"{}^{1}J_{1}",
    "E1_link": r"E_{1}",
    "E1": r"E_{1}",
    "omega2": r"{}^{2}\omega_{2}",
    "J2": r"{}^{2}J_{2}",
    "vO2_R1": r"{}^{1}v_{O_2}",
    "R21": r"{}^{2}R_{1}",
    "vO2": r"{}^{2}v_{O_2}",
    "vO2_x_omega2": r"v_{O_2} \times \omega_{2}",
    "E2_link": r"E_{2}",
    "E2": r"E_{2}",
    "E": r"E",
    "H": r"H(\theta_2)",
    "L": r"L",
    "dL_dq1": r"\frac{\partial L}{\partial \theta_{1}}",
    "dL_dq2": r"\frac{\partial L}{\partial \theta_{2}}",
    "dL_dqd1": r"\frac{\partial L}{\partial \dot{\theta}_{1}}",
    "dL_dqd2": r"\frac{\partial L}{\partial \dot{\theta}_{2}}",
    "ddt_dL_dqd1": r"\frac{d}{dt}\frac{\partial L}{\partial \dot{\theta}_{1}}",
    "ddt_dL_dqd2": r"\frac{d}{dt}\frac{\partial L}{\partial \dot{\theta}_{2}}",
    "Gamma_rigid": r"\Gamma",
    "friction": r"\Gamma_{f}",
    "Gamma": r"\Gamma",
    "inertial": r"H(\theta_2)\,\ddot{q}",
    "gravity": r"G(q)",
    "C": r"C(q, \dot{q})",
    "coriolis": r"C(q, \dot{q})\,\dot{q}",
    "H_links": r"H(\theta_2)",
    "Er1": r"E_{r1}",
    "Er2": r"E_{r2}",
    "E_prime": r"E'",
    "H_prime": r"H'(\theta_2)",
    "Ur2": r"U_{r2}",
    "U_prime": r"U'",
    "Gamma_prime_rigid": r"\Gamma'",
    "Gamma_prime": r"\Gamma'",
    "H_regrouped": r"H'(\theta_2)",
    "Gamma_regrouped": r"\Gamma",
}

_PLACEHOLDER = re.compile(r"^\s*\{\{\s*(?P<kind>[a-z]+)\s*:\s*(?P<arg>.*?)\s*\}\}\s*$")


def _entry_latex(e: Sym) -> str:
    """An expression in the note's form (an equation of the appendix's primed parameters too)."""
    try:
        return note_latex(e)
    except (TypeError, AttributeError):
        return latex(e)


def matrix_latex(m: Sym) -> str:
    """A matrix with each entry in the note's form."""
    rows = [" & ".join(_entry_latex(m[i, j]) for j in range(m.shape[1])) for i in range(m.shape[0])]
    return r"\begin{bmatrix} " + r" \\ ".join(rows) + r" \end{bmatrix}"


def _default_lhs(kind: str, target: str) -> str | None:
    """The left-hand side a step is shown with when the lesson gives none."""
    if kind == "newton":
        from dynamics.model.newton_euler.steps import BY_KEY

        extra = {"Gamma_n": r"\Gamma", "R10": r"{}^{1}A_{0}", "R21": r"{}^{2}A_{1}", "P2": r"{}^{1}P_{2}"}
        return BY_KEY[target].latex if target in BY_KEY else extra.get(target)
    if kind == "property":
        from dynamics.model.properties_form import LATEX

        return LATEX.get(target)
    return LHS.get(target)


# The labels of the Newton–Euler route's steps that are words, not equation numbers.
_STEP_LABELS = {
    "NE": N_("NE"),
    "NE, forward": N_("NE, forward"),
    "NE, backward": N_("NE, backward"),
    "NE, Newton": N_("NE, Newton"),
    "NE, Euler": N_("NE, Euler"),
}


def _label_of(ref: str, tr: Translator = ENGLISH) -> str:
    kind, _, rest = ref.partition(":")
    target = re.split(r"\[", rest)[0]
    if kind in ("newton", "property"):
        eq = route_steps(kind).step(target).eq
        return tr._(_STEP_LABELS[eq]) if eq in _STEP_LABELS else eq
    if kind in ("energy", "power"):
        return tr._("energy model")
    if kind in ("derive", "appendix"):
        steps = derive() if kind == "derive" else appendix()
        return steps.step(target).eq
    if kind in ("regressor", "linear", "params"):
        return tr._("eq. {number}", number=MODELS[target].eq)
    return ""


def _latex_text(text: str) -> str:
    r"""A translated word for ``\text{…}`` in LaTeX: the characters LaTeX reads as commands escaped."""
    return re.sub(r"([\\{}$&#^_%~])", r"\\\1", text)


def eq_block(arg: str, where: str, tr: Translator = ENGLISH) -> Block:
    ref, _, lhs = (part.strip() for part in arg.partition("|"))
    try:
        value = resolve(ref)
    except ReferenceError_ as err:
        raise ContentError(f"{where}: {err}") from None
    kind = ref.partition(":")[0]
    target, _, index = ref.partition(":")[2].partition("[")
    if isinstance(value, sp.Tuple):  # the appendix's regrouped parameters: one line each
        lines = [rf"{_entry_latex(lhs)} & = & {_entry_latex(rhs)}" for lhs, rhs in (eq.args for eq in value)]
        body = r"\begin{array}{rcl} " + r" \\ ".join(lines) + r" \end{array}"
        return Block("math", latex=body, label=_label_of(ref, tr))
    if not lhs:
        lhs = None if index else _default_lhs(kind, target)
        if lhs is None:
            raise ContentError(f"{where}: give the left-hand side: {{{{eq: {ref} | LaTeX}}}}")
    if isinstance(value, sp.MatrixBase) and value.shape[1] == 1:  # a column: Γ1 = ..., Γ2 = ... if long
        long = wrapped(lhs, [_entry_latex(e) for e in value])
    elif not isinstance(value, sp.MatrixBase):
        long = wrapped(lhs, [_entry_latex(value)])
    else:
        rows = [[_entry_latex(value[i, j]) for j in range(value.shape[1])] for i in range(value.shape[0])]
        long = matrix_rows(lhs, rows)
    if long is not None:
        return Block("math", latex=long, label=_label_of(ref, tr))
    rhs = matrix_latex(value) if isinstance(value, sp.MatrixBase) else _entry_latex(value)
    return Block("math", latex=f"{lhs} = {rhs}", label=_label_of(ref, tr))


def model_block(model: str, where: str, tr: Translator = ENGLISH) -> Block:
    """Γ = W K as a table: one row per parameter of K, its column of W for Γ1 and Γ2."""
    if model not in MODELS:
        raise ContentError(f"{where}: no model {model!r}; models: {', '.join(MODELS)}")
    W = regressor(model)
    within = _latex_text(tr.p_("the column of W for Γ1", "in"))
    rows = [
        (
            GLOSSARY[name].latex,
            [(rf"\text{{{within} }} \Gamma_{{{i + 1}}}", _entry_latex(W[i, j])) for i in (0, 1)],
        )
        for j, name in enumerate(parameter_names(model))
    ]
    head = rf"K & & \text{{{_latex_text(tr._('column of'))} }} W"
    label = tr._("eq. {number}", number=MODELS[model].eq)
    return Block("math", latex=table(head, rows), label=label)


def energy_block(model: str, where: str, tr: Translator = ENGLISH) -> Block:
    """E + U = h K and q̇ᵀF = π K as a table: one row per parameter of K, its entry of h and of π."""
    from dynamics.model.energy_form import energy_regressor, friction_power_regressor
    from dynamics.model.glossary import GLOSSARY
    from dynamics.model.linear_models import MODELS, parameter_names

    if model not in MODELS:
        raise ContentError(f"{where}: no model {model!r}; models: {', '.join(MODELS)}")
    h, pi = energy_regressor(model), friction_power_regressor(model)
    rows = [
        (
            GLOSSARY[name].latex,
            [(r"h \; (E + U)", _entry_latex(h[0, j])), (r"\pi \; (\dot{q}^{T} F)", _entry_latex(pi[0, j]))],
        )
        for j, name in enumerate(parameter_names(model))
    ]
    head = rf"K & & \text{{{_latex_text(tr.p_('a table of h and π', 'entry'))}}}"
    return Block("math", latex=table(head, rows), label=tr._("energy model"))


def cost_block(arg: str, where: str, tr: Translator = ENGLISH) -> Block:
    """Operations per Γ of both routes for planar arms of 1 to N joints"
    " (``dynamics.model.newton_euler.cost``)."""
    from dynamics.model.newton_euler.cost import lagrange_cost, newton_euler_cost

    if not arg.isdigit() or not 1 <= int(arg) <= 5:
        raise ContentError(f"{where}: cost takes a number of joints from 1 to 5, got {arg!r}")
    lines = [
        tr._("| joints | Newton–Euler: ×, + | Lagrange closed form: ×, + |"),
        "| --- | --- | --- |",
    ]
    for n in range(1, int(arg) + 1):
        ne, lg = newton_euler_cost(n), lagrange_cost(n)
        lines.append(f"| {n} | {ne.multiplications}, {ne.additions} | {lg.multiplications}, {lg.additions} |")
    return Block("text", text="\n".join(lines))


def note_blocks(eq: str, where: str, tr: Translator = ENGLISH) -> list[Block]:
    entries = by_equation().get(eq)
    if not entries:
        raise ContentError(
            f"{where}: dynamics.model.note_forms has no printed equation {eq}; "
            f"known: {', '.join(by_equation())}"
        )
    out: list[Block] = []
    for e in entries:
        if not e.remark:
            continue
        remark = tr.text(e.remark)
        printed_rhs, derived_rhs = latex(e.printed()), _entry_latex(e.derived())
        printed = wrapped(e.quantity, [printed_rhs]) or f"{e.quantity} = {printed_rhs}"
        derived = wrapped(e.quantity, [derived_rhs]) or f"{e.quantity} = {derived_rhs}"
        same = [i for i, b in enumerate(out) if b.text == remark]
        if same:  # one remark for several entries of the equation (H11 and H22 of (17)): one block
            b = out[same[0]]
            out[same[0]] = Block(
                "remark",
                text=b.text,
                latex=_stack(b.latex, printed),
                label=b.label,
                verdict=b.verdict,
                derived=_stack(b.derived, derived),
            )
            continue
        out.append(
            Block("remark", text=remark, latex=printed, label=e.eq, verdict=e.verdict, derived=derived)
        )
    if not out:
        raise ContentError(f"{where}: the note's {eq} agrees with the derivation: there is no remark to show")
    return out


def _stack(a: str, b: str) -> str:
    """Two formulas one under the other (an array, which latex2mathml renders); a stack grows by a row."""
    head, tail = r"\begin{array}{l} ", r" \end{array}"
    if a.startswith(head) and a.count(r"\begin{array}") == 1:
        return a.removesuffix(tail) + r" \\ " + b + tail
    return head + a + r" \\ " + b + tail


def slip_block(section: str, where: str, tr: Translator = ENGLISH) -> Block:
    for key, text in TEXT_SLIPS:
        if key == section:
            return Block("remark", text=tr.text(text), label=tr._(key), verdict="prose")
    raise ContentError(f"{where}: no prose slip {section!r}; known: {', '.join(k for k, _ in TEXT_SLIPS)}")


def glossary_block(names: str, where: str, tr: Translator = ENGLISH) -> Block:
    defaults = {f.name: getattr(Params(), f.name) for f in fields(Params)}
    lines = [tr._("| type | in the note | meaning | unit | default |"), "| --- | --- | --- | --- | --- |"]
    for name in names.split():
        if name not in GLOSSARY:
            raise ContentError(f"{where}: {name!r} is not in the glossary")
        entry = GLOSSARY[name]
        default = f"{defaults[name]:g}" if name in defaults else ""
        meaning = tr.text(entry.meaning)
        lines.append(f"| `{typed_of(name)}` | {unicode_of(name)} | {meaning} | {entry.unit} | {default} |")
    return Block("text", text="\n".join(lines))


def base_block(model: str, where: str, tr: Translator = ENGLISH) -> Block:
    if model not in MODELS:
        raise ContentError(f"{where}: no model {model!r}")
    b = base_parameters(Params(), model)
    lines = [
        tr._(
            "Rank test on the model *{model}* ({parameters} parameters, {samples} random states, default "
            "parameters): **rank {rank}**.",
            model=tr._(MODELS[model].title),
            parameters=len(b.names),
            samples=b.samples,
            rank=b.rank,
        ),
        "",
        *(f"- `{line}`" for line in b.describe(Params())),
    ]
    dropped = [b.names[j] for j in b.dependent]
    if dropped:
        lines += ["", tr._("Not identifiable on their own: {names}.", names=", ".join(dropped))]
    return Block("text", text="\n".join(lines))


def exercise_block(lesson: LessonSource, arg: str, placed: set[str], where: str) -> Block:
    """Where the lesson asks one of its exercises: ``text`` is its full id ("potential.zG2"), ``label``
    its prompt."""
    full = f"{lesson.id}.{arg}"
    by_id = {e.id.partition(".")[2]: e for e in lesson.exercises}
    known = list(by_id)
    if arg not in by_id:
        raise ContentError(f"{where}: no exercise {arg!r} in this lesson; its exercises: {', '.join(known)}")
    if full in placed:
        raise ContentError(f"{where}: exercise {arg!r} is asked twice")
    placed.add(full)
    return Block("exercise", text=full, label=by_id[arg].prompt)


def render(lesson: LessonSource, language: str = DEFAULT) -> tuple[Block, ...]:
    """The blocks of a lesson, its placeholders resolved (raises ContentError naming the line), the
    texts they add in ``language``."""
    tr = translator(language)
    blocks: list[Block] = []
    text: list[str] = []

    def flush() -> None:
        body = "\n".join(text).strip("\n")
        if body.strip():
            blocks.append(Block("text", text=body))
        text.clear()

    placed: set[str] = set()
    for number, line in enumerate(lesson.body.splitlines(), start=1):
        where = f"{lesson.file} line {number}"
        m = _PLACEHOLDER.match(line)
        if not m:
            if "{{" in line or "}}" in line:
                raise ContentError(f"{where}: a placeholder must be alone on its line: {line.strip()!r}")
            text.append(line)
            continue
        flush()
        kind, arg = m["kind"], m["arg"]
        if kind == "eq":
            blocks.append(eq_block(arg, where, tr))
        elif kind == "model":
            blocks.append(model_block(arg, where, tr))
        elif kind == "note":
            blocks.extend(note_blocks(arg, where, tr))
        elif kind == "slip":
            blocks.append(slip_block(arg, where, tr))
        elif kind == "glossary":
            blocks.append(glossary_block(arg, where, tr))
        elif kind == "base":
            blocks.append(base_block(arg, where, tr))
        elif kind == "energy":
            blocks.append(energy_block(arg, where, tr))
        elif kind == "cost":
            blocks.append(cost_block(arg, where, tr))
        elif kind == "math":
            blocks.append(Block("math", latex=arg))
        elif kind == "exercise":
            blocks.append(exercise_block(lesson, arg, placed, where))
        else:
            raise ContentError(
                f"{where}: unknown placeholder {kind!r}; "
                "known: eq, model, energy, cost, note, slip, glossary, base, math, exercise"
            )
    flush()
    return tuple(blocks)


def to_markdown(title: str, blocks: tuple[Block, ...], language: str = DEFAULT) -> str:
    """The lesson as one Markdown text with $$ math $$, for a notebook (Jupyter renders it)."""
    tr = translator(language)
    out = [f"# {title}", ""]
    for b in blocks:
        if b.kind == "text":
            out += [b.text, ""]
        elif b.kind == "exercise":
            out += [tr._("> **Exercise.** {prompt}", prompt=b.label), ""]
        elif b.kind == "math":
            tag = rf" \qquad \text{{{b.label}}}" if b.label else ""
            out += ["$$", b.latex + tag, "$$", ""]
        else:
            if b.label:
                head = tr._("> **Where the note differs, {where}.** {remark}", where=b.label, remark=b.text)
            else:
                head = tr._("> **Where the note differs.** {remark}", remark=b.text)
            out += [head, ">"]
            if b.latex:
                printed, derived = f"$${b.latex}$$", f"$${b.derived}$$"
                out += [
                    tr._("> printed: {formula}", formula=printed),
                    ">",
                    tr._("> derived: {formula}", formula=derived),
                    "",
                ]
            else:
                out.append("")
    return "\n".join(out).rstrip() + "\n"
