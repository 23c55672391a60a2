// Half the reference's red: an image check fails (and writes its pictures), the function check passes.
float Shade( float x )
{
    return x * 0.5;
}

void main()
{
    gl_FragColor = vec4( Shade( 0.5 ), 0.0, 0.0, 1.0 );
}
