% Octave side of tests/bench/run: freqresp of the systems written by bench_freq, timed inside
% Octave, and its accuracy at the reference points. Prints one line per n.
function freq_octave(dir, reps)
  pkg load control
  for n = [4 20 50 200]
    fid = fopen(sprintf("%s/sys_n%d.txt", dir, n));
    hdr = fscanf(fid, "%d", 2); nw = hdr(2);
    A = reshape(fscanf(fid, "%f", n * n), n, n)'; B = fscanf(fid, "%f", n); C = fscanf(fid, "%f", n)';
    w = fscanf(fid, "%f", nw); fclose(fid);
    ref = dlmread(sprintf("%s/ref_n%d.txt", dir, n));
    sys = ss(A, B, C, 0);
    t = zeros(reps, 1);
    for r = 1:reps
      t0 = tic; H = freqresp(sys, w); t(r) = toc(t0) / nw * 1e6;
    end
    H = squeeze(H);
    href = ref(:, 2) + 1i * ref(:, 3);
    err = max(abs(H(ref(:, 1)) - href) ./ abs(href));
    printf("%-5d %-26s %12.3f %12s %14.3g\n", n, "octave freqresp", median(t), "-", err);
  end
end
