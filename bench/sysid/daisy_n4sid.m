## daisy_n4sid (csv, m, order, out)
##
## Identifies an innovation-form model with octave-control's n4sid (SLICOT
## IB01AD/IB01BD) from the CSV file csv (one header row; the first m columns
## are the inputs, the rest the outputs) and writes its matrices to the text
## file out, one per line: name, rows, cols, then the entries row by row
## (%.17g). Every channel is centred by its mean (written as u_mean and
## y_mean) and divided by its standard deviation before n4sid, as cvarl
## scales them (unscaled, n4sid's SLICOT routines raise floating-point
## exceptions without end on steamgen); the model is mapped back to data
## units: B / s_u, s_y C, s_y D / s_u, K / s_y, s_y Ry s_y.
##
## order > 0: n4sid at that order (its default horizon for a given order,
## s = min (2 n, n + 10) block rows). order = 0: n4sid's own order, by its
## largest logarithmic gap of the singular values (tol < 0) over its default
## horizon; its default tolerance (tol = 0, a rank test at machine
## precision) asks the user to confirm an order of about a hundred.
##
## n4sid's model is x(k+1) = A x + B u + K e, y = C x + D u + e with K the
## Kalman gain in its third output (info.K): cvarl's innovation form.
function daisy_n4sid (csv, m, order, out)
  pkg load control
  data = dlmread (csv, ",", 1, 0);
  u = data(:, 1:m);
  y = data(:, m+1:end);
  u_mean = mean (u, 1);
  y_mean = mean (y, 1);
  su = std (u, 0, 1);
  sy = std (y, 0, 1);
  dat = iddata ((y - y_mean) ./ sy, (u - u_mean) ./ su);
  if (order > 0)
    [sys, ~, info] = n4sid (dat, order);
  else
    [sys, ~, info] = n4sid (dat, "tol", -1, "confirm", false);
  endif
  fid = fopen (out, "w");
  put = @(name, a) fprintf (fid, "%s %d %d%s\n", name, rows (a), columns (a),
                            sprintf (" %.17g", a.'));
  put ("A", sys.a);
  put ("B", sys.b ./ su);
  put ("C", sy.' .* sys.c);
  put ("D", sy.' .* sys.d ./ su);
  put ("K", info.K ./ sy);
  put ("R", sy.' .* info.Ry .* sy);
  put ("u_mean", u_mean);
  put ("y_mean", y_mean);
  fclose (fid);
endfunction
