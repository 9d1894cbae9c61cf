// The decimated sample history of one law: the columns the plots and the 3-D view need, copied
// out of each `run` batch into preallocated typed arrays (no per-frame garbage).
export class Trace {
  /** @param {string[]} columns all batch columns, in order; @param {string[]} names the ones kept */
  constructor(columns, names, capacity) {
    this.width = columns.length;
    this.names = names;
    this.offsets = names.map((n) => {
      const i = columns.indexOf(n);
      if (i < 0) throw new Error(`no column ${n}`);
      return i;
    });
    this.data = names.map(() => new Float64Array(capacity));
    this.byName = Object.fromEntries(names.map((n, i) => [n, this.data[i]]));
    this.capacity = capacity;
    this.length = 0;
  }

  /** Appends the rows of a Float64Array batch (width values per row). */
  append(batch) {
    const rows = batch.length / this.width;
    for (let r = 0; r < rows && this.length < this.capacity; r++) {
      const base = r * this.width;
      for (let c = 0; c < this.offsets.length; c++) this.data[c][this.length] = batch[base + this.offsets[c]];
      this.length++;
    }
  }

  /** The recorded values of one column (a view, not a copy). */
  view(name) {
    return this.byName[name].subarray(0, this.length);
  }
}
