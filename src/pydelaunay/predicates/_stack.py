"""Work arrays on the stack for the exact stages of the predicates.

An exact stage (expansion arithmetic after the floating-point filter failed) needs a few
dozen doubles of scratch. ``np.empty`` puts them on the heap: a ``malloc``, a ``free`` and
numba's reference counts on the buffer and on every slice of it handed to a helper. On a
small refinement with many near-degenerate tests (the 1 degree wedge, the screw seat's
thread) those counts and allocations were about a quarter of the time in ``perf``.

``stack_empty(n)`` (``n`` a literal integer) is a float64 array of ``n`` entries in the
calling function's stack frame (one ``alloca`` in its entry block, so a loop does not grow
the stack), without a ``meminfo``: numba's reference counting skips it. It lives as long as
the function that made it: it must never be returned or stored beyond that call, only
sliced and passed down, as the predicates' stages do. Its contents start undefined, as
``np.empty``'s.

With no heap buffer left, the stages and the expansion helpers they call compile with
``_nrt=False``: without it numba still calls its increment and decrement (which return at
once on the missing ``meminfo``) for every slice and every helper call, and those calls
alone were still a quarter of the 1 degree wedge's samples.
"""
from llvmlite import ir
from numba import types
from numba.extending import intrinsic
from numba.np.arrayobj import make_array, populate_array


@intrinsic
def stack_empty(typingctx, n):
    """A float64 array of ``n`` (a literal integer) entries on the caller's stack."""
    if not isinstance(n, types.IntegerLiteral) or n.literal_value <= 0:
        return None
    size = int(n.literal_value)
    arrty = types.Array(types.float64, 1, "C")
    sig = arrty(n)

    def codegen(context, builder, signature, args):
        with builder.goto_entry_block():
            buf = builder.alloca(ir.ArrayType(ir.DoubleType(), size))
        data = builder.bitcast(buf, ir.DoubleType().as_pointer())
        ary = make_array(arrty)(context, builder)
        intp = context.get_value_type(types.intp)
        populate_array(ary, data=data, shape=[ir.Constant(intp, size)],
                       strides=[ir.Constant(intp, 8)], itemsize=ir.Constant(intp, 8),
                       meminfo=None)
        return ary._getvalue()

    return sig, codegen
