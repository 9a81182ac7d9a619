# The Bit-Bots colour-picker form: three colours of one set, lists with a trailing comma
color_values:
    greenField:
        red: [0, 1, 200,]
        green: [160, 161,
                10,]
        blue: [0, 1, 30,]
