"""A software prefetch for numba kernels whose next memory accesses are known early.

Delaunay refinement spends most of its time waiting for memory: each queue entry names a
triangle slot anywhere in arrays of tens of megabytes, and the cavity search then reads the
slots around it. The entry after the one being processed is known a whole insertion ahead
(about a microsecond, ten times a cache miss), so its slot can be fetched while the current
one is worked on. ``prefetch(a, i)`` asks the processor to bring the cache line of ``a[i]``
in (LLVM's ``llvm.prefetch``: a read, kept in every cache level); it is a hint, never a load,
so it changes no result. The address is computed without a bounds check: callers pass
indices that are valid for ``a`` (slots and vertices named by the mesh), as for a load.
"""
from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def prefetch(typingctx, arr, idx):
    """Hint that ``arr[idx]`` (a 1-d array, an integer index) will be read soon."""
    if not (isinstance(arr, types.Array) and arr.ndim == 1 and isinstance(idx, types.Integer)):
        return None
    sig = types.void(arr, idx)

    def codegen(context, builder, signature, args):
        aryty, idxty = signature.args
        ary = context.make_array(aryty)(context, builder, args[0])
        index = context.cast(builder, args[1], idxty, types.intp)
        ptr = cgutils.get_item_pointer(context, builder, aryty, ary, [index],
                                       wraparound=False)
        byte_ptr = builder.bitcast(ptr, ir.IntType(8).as_pointer())
        i32 = ir.IntType(32)
        fnty = ir.FunctionType(ir.VoidType(), [byte_ptr.type, i32, i32, i32])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.prefetch.p0")
        # (read, the highest locality, a data cache)
        builder.call(fn, [byte_ptr, ir.Constant(i32, 0), ir.Constant(i32, 3),
                          ir.Constant(i32, 1)])
        return context.get_dummy_value()

    return sig, codegen
