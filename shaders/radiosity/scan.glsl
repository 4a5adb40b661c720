// An inclusive prefix sum over the workgroup's SCAN_THREADS invocations
// (Hillis–Steele: log2 steps, each adding the partial sum `d` places back),
// for placing each row's runs, the CSR row starts and the prefix sums of
// flags (lecture sections 51.3 and 51.5). The includer defines SCAN_THREADS (the workgroup size, a power of
// two) and SCAN, a shared uint array of at least 2 SCAN_THREADS that this
// overwrites; every invocation must call it (it has barriers).
uint inclusive_scan(uint t, uint x) {
    barrier();
    SCAN[t] = x;
    barrier();
    uint from = 0u;
    for (uint d = 1u; d < SCAN_THREADS; d <<= 1) {
        uint to = SCAN_THREADS - from;
        SCAN[to + t] = SCAN[from + t] + (t >= d ? SCAN[from + t - d] : 0u);
        barrier();
        from = to;
    }
    return SCAN[from + t];
}
