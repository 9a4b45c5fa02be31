## write_matrix.m - one matrix of the reference data files: its name, then its rows with 17
## significant digits.

function write_matrix (fid, name, M)
  fprintf (fid, "%s\n", name);
  fprintf (fid, [repmat(" %.17g", 1, columns(M)) "\n"], M.');
endfunction
