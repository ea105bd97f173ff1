# Channel and state names in UTF-8, long enough to be wrapped and cut in plot legends and
# titles (tests/test_cli.c: test_utf8_plot_labels).
format: trike/1
kind: state_space
name: "Ωmega ÄÖÜ trike with a name that is long enough to be cut in a plot title, and Ωs ÄÖÜ ÄÖÜ ÄÖÜ ÄÖÜ"
states: ["ä_ö_ü_ß_α_β_γ_δ_ε_ζ_η_θ_ι_κ", "Ω_Ω_Ω_Ω_Ω_Ω_Ω_Ω_Ω_Ω_Ω_Ω_Ω_Ω"]
inputs: ["éééééééééééééééééééééééééééééé"]
outputs: ["ééééééééééééééééééééééééééééééé"]
A: [[-1, 4], [-4, -1]]
B: [[1], [0]]
C: [[1, 0]]
