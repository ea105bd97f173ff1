% Octave side of tests/bench/output: freqresp of the system in FILE (bench_freq's
% sys_n<N>.txt: "n nw", A row by row, B, C, the frequencies in rad/s), timed inside Octave
% with tic/toc, median of REPS. Prints one line with the median in seconds.
function bode_octave(file, reps)
  pkg load control
  fid = fopen(file);
  hdr = fscanf(fid, "%d", 2); n = hdr(1); nw = hdr(2);
  A = reshape(fscanf(fid, "%f", n * n), n, n)'; B = fscanf(fid, "%f", n); C = fscanf(fid, "%f", n)';
  w = fscanf(fid, "%f", nw); fclose(fid);
  sys = ss(A, B, C, 0);
  t = zeros(reps, 1);
  for r = 1:reps
    t0 = tic; H = freqresp(sys, w); t(r) = toc(t0);
  end
  printf("octave freqresp, n = %d, %d frequencies: median %.4f s (%d repeats)\n", n, nw, median(t), reps);
end
